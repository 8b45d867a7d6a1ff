# tests/cli/live_ref.py - the library's live stream (rp_live) on raw float
# samples through ctypes: what a LADSPA host's output is compared with.
#   python3 live_ref.py LIBREPARAM.so IN.f32 OUT.f32 CHANNELS KERNEL SPEED RAMP
# KERNEL is an rp_kernel value; SPEED is set at the first frame, ramped
# over RAMP frames, as the plugin's first block does.
import ctypes, sys, array, struct
lib = ctypes.CDLL(sys.argv[1])
inp, outp, ch, kernel, speed, ramp = sys.argv[2], sys.argv[3], int(sys.argv[4]), int(sys.argv[5]), float(sys.argv[6]), int(sys.argv[7])
x = array.array('f'); x.frombytes(open(inp, 'rb').read())
lib.rp_live_new.restype = ctypes.c_void_p
lib.rp_live_new.argtypes = [ctypes.c_int, ctypes.c_int, ctypes.c_double, ctypes.c_longlong, ctypes.c_longlong, ctypes.POINTER(ctypes.c_int)]
lib.rp_live_set_speed.argtypes = [ctypes.c_void_p, ctypes.c_double, ctypes.c_longlong]
lib.rp_live_process.argtypes = [ctypes.c_void_p, ctypes.c_void_p, ctypes.c_void_p, ctypes.c_size_t]
err = ctypes.c_int()
L = lib.rp_live_new(ch, kernel, 48000.0, 0, 480000, ctypes.byref(err))
# a LADSPA control port is a float: the speed as the plugin sees it
speed = struct.unpack('f', struct.pack('f', speed))[0]
lib.rp_live_set_speed(L, speed, ramp)
y = array.array('f', bytes(len(x) * 4))
xa = (ctypes.c_float * len(x)).from_buffer(x); ya = (ctypes.c_float * len(y)).from_buffer(y)
lib.rp_live_process(L, xa, ya, len(x) // ch)
open(outp, 'wb').write(y.tobytes())
