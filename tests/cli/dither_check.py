#!/usr/bin/env python3
"""tests/cli/dither_check.py - the 16-bit dither measured (issue 21).

Makes a -90 dBFS tone as raw float samples, has reparam write it to 16-bit
WAV with and without dither (-v 1, linear: the samples pass unchanged, so
what changes is the rounding alone), and measures the error signal:

  - with dither: its power is TPDF's 1/4 step^2 (rounding 1/12 + the
    triangular noise 1/6) within 0.5 dB, its spectrum flat within 1 dB
    over eight bands, and the tone's 3rd and 5th harmonics not above the
    noise (no truncation distortion);
  - without it: the harmonics stand 20 dB or more above the floor (so the
    test can see the distortion it looks for).

  python3 dither_check.py REPARAM WORKDIR   -> exit 0, or 1 with the reason
"""
import subprocess
import sys
import wave

import numpy as np

rp, work = sys.argv[1], sys.argv[2]
fs, n = 48000, 131072
k = round(1000 * n / fs)                 # the tone on an FFT bin: no leakage
amp = 10 ** (-90 / 20)
t = np.arange(n)
x = (amp * np.sin(2 * np.pi * k * t / n)).astype(np.float32)
x.tofile(f"{work}/tone.f32")
fails = []


def run(out, *extra):
    subprocess.run([rp, "--quiet", "--raw", "f32", "--rate", str(fs), "--channels", "1",
                    "-v", "1", "-q", "linear", "-b", "16", *extra, f"{work}/tone.f32",
                    out], check=True)
    with wave.open(out) as w:
        assert w.getsampwidth() == 2 and w.getnframes() == n, "not 16-bit, or a wrong length"
        return np.frombuffer(w.readframes(n), dtype="<i2").astype(np.float64)


def spectrum(e):
    return np.abs(np.fft.rfft(e)) ** 2 / n


for dithered in (True, False):
    y = run(f"{work}/tone-{'d' if dithered else 'n'}.wav", *([] if dithered else ["--no-dither"]))
    e = y - x.astype(np.float64) * 32768.0
    p = spectrum(e)
    lo, hi = int(100 * n / fs), int(20000 * n / fs)
    floor = np.median(p[lo:hi]) / np.log(2)      # a bin's mean from its median (exponential)
    harm = max(p[3 * k], p[5 * k])
    excess = 10 * np.log10(harm / floor)
    if dithered:
        power = 10 * np.log10(np.var(e) / 0.25)
        if abs(power) > 0.5:
            fails.append(f"dither: error power {power:+.2f} dB from TPDF's 1/4 step^2")
        bands = np.array_split(p[lo:hi], 8)
        means = 10 * np.log10([b.mean() for b in bands])
        if means.max() - means.min() > 1.0:
            fails.append(f"dither: the noise is not flat: bands {np.round(means, 2)} dB")
        if excess > 10:
            fails.append(f"dither: a harmonic {excess:.1f} dB above the noise (distortion)")
        print(f"dither: noise {power:+.2f} dB from 1/4 step^2, bands within "
              f"{means.max() - means.min():.2f} dB, harmonics {excess:+.1f} dB")
    else:
        if excess < 20:
            fails.append(f"--no-dither: harmonics only {excess:.1f} dB above the floor: "
                         "the test cannot see distortion")
        print(f"no dither: harmonics {excess:+.1f} dB above the floor")
for f in fails:
    print("FAIL:", f)
sys.exit(1 if fails else 0)
