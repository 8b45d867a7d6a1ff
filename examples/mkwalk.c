/*
 * mkwalk.c - the demo's signal: a mocap-like walk cycle, as CSV columns at
 * 120 Hz (time, then hip, knee and ankle flexion and the pelvis height),
 * 4 seconds. Joint angles of a gait are a fundamental at the step rate
 * with a few harmonics; this is that, deterministic, so the demo's output
 * is the same on every machine.
 *
 *   mkwalk > walk.csv
 */
#include <math.h>
#include <stdio.h>

int main(void)
{
    const double rate = 120.0, step = 0.9, two_pi = 6.283185307179586;
    int i, n = 4 * 120;
    printf("time,hip,knee,ankle,pelvis_y\n");
    for (i = 0; i < n; i++) {
        double t = i / rate, ph = two_pi * step * t;
        double hip = 20.0 * sin(ph) + 4.0 * sin(2 * ph + 0.6);
        double knee = 30.0 + 28.0 * sin(ph - 1.2) + 10.0 * sin(2 * ph - 0.4);
        double ankle = 8.0 * sin(ph + 2.1) + 5.0 * sin(2 * ph + 1.0);
        double pelvis = 95.0 + 1.5 * cos(2 * ph);
        printf("%.4f,%.3f,%.3f,%.3f,%.3f\n", t, hip, knee, ankle, pelvis);
    }
    return 0;
}
