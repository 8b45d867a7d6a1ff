# tests/cli/steps.py - what a host's automated output must keep (tests/cli/
# hosts.sh): no sample-to-sample step larger than a clean tone's at the
# fastest speed the automation reaches, and no energy above the band the
# input's content can reach at that speed (a click is broadband).
#   python3 steps.py FILE.f32 CHANNELS AMP HZ UMAX FACTOR BAND_HZ LIMIT_DB
# AMP 0 (noise): the energy alone. The first and the last 0.1 s (the
# head's start, the input's end) are left out. Exit 1 where either is past its bound.
import sys
import numpy as np
path, ch = sys.argv[1], int(sys.argv[2])
amp, hz, umax, factor = (float(v) for v in sys.argv[3:7])
band, limit = float(sys.argv[7]), float(sys.argv[8])
x = np.fromfile(path, dtype=np.float32).astype(float).reshape(-1, ch)[:, 0][4800:-4800]
bad = 0
if amp > 0:
    d = np.abs(np.diff(x))
    i = int(np.argmax(d))
    clean = amp * 2 * np.pi * hz * umax / 48000
    print("step %.5f at %.3f s, a clean tone's at %.2f %.5f" % (d[i], (i + 4800) / 48000, umax, clean))
    bad |= d[i] > clean * factor
X = np.abs(np.fft.rfft(x * np.hanning(len(x)))) ** 2
f = np.fft.rfftfreq(len(x), 1 / 48000)
db = 10 * np.log10(np.sum(X[f > band]) / np.sum(X) + 1e-300)
print("energy above %.0f Hz: %.1f dB" % (band, db))
bad |= db > limit
sys.exit(1 if bad else 0)
