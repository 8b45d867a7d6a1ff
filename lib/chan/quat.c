/*
 * quat.c - rotations as quaternions for --rotations quat (doc/DESIGN.md,
 * "Quaternion rotations"): a joint's three Euler angles, in that joint's
 * own channel order, to a unit quaternion and back.
 *
 * BVH applies a joint's rotation channels in the order they are listed:
 * "Zrotation Xrotation Yrotation" is R = Rz(z) Rx(x) Ry(y), acting on
 * column vectors. A quaternion q = (w, x, y, z) is the same rotation as
 * the product of the three axis quaternions in that order.
 */
#include <math.h>

#include "quat.h"

#define DEG (3.14159265358979323846 / 180.0)

static int axis_index(char a)
{
    return a == 'X' ? 0 : a == 'Y' ? 1 : 2;
}

static void mul(const double a[4], const double b[4], double out[4])
{
    double w = a[0] * b[0] - a[1] * b[1] - a[2] * b[2] - a[3] * b[3];
    double x = a[0] * b[1] + a[1] * b[0] + a[2] * b[3] - a[3] * b[2];
    double y = a[0] * b[2] - a[1] * b[3] + a[2] * b[0] + a[3] * b[1];
    double z = a[0] * b[3] + a[1] * b[2] - a[2] * b[1] + a[3] * b[0];
    out[0] = w, out[1] = x, out[2] = y, out[3] = z;
}

void rpi_quat_from_euler(const double deg[3], const char axes[3], double q[4])
{
    int n;
    q[0] = 1, q[1] = q[2] = q[3] = 0;
    for (n = 0; n < 3; n++) {
        double h = deg[n] * DEG / 2, e[4] = { cos(h), 0, 0, 0 }, t[4];
        e[1 + axis_index(axes[n])] = sin(h);
        mul(q, e, t);
        q[0] = t[0], q[1] = t[1], q[2] = t[2], q[3] = t[3];
    }
}

/* The nearest value to `near` that is `x` plus whole turns (degrees). */
static double near_turn(double x, double near)
{
    return x + 360.0 * floor((near - x) / 360.0 + 0.5);
}

void rpi_euler_from_quat(const double q[4], const char axes[3], const double near[3],
                     double deg[3])
{
    double w = q[0], x = q[1], y = q[2], z = q[3], M[3][3], s, sb;
    double cand[2][3], cost[2];
    int i = axis_index(axes[0]), j = axis_index(axes[1]), k = axis_index(axes[2]), n, m;
    M[0][0] = 1 - 2 * (y * y + z * z), M[0][1] = 2 * (x * y - w * z), M[0][2] = 2 * (x * z + w * y);
    M[1][0] = 2 * (x * y + w * z), M[1][1] = 1 - 2 * (x * x + z * z), M[1][2] = 2 * (y * z - w * x);
    M[2][0] = 2 * (x * z - w * y), M[2][1] = 2 * (y * z + w * x), M[2][2] = 1 - 2 * (x * x + y * y);
    /* R = Ri(a) Rj(b) Rk(c): the sign of the permutation (i j k) */
    s = (j == (i + 1) % 3) ? 1.0 : -1.0;
    sb = s * M[i][k];
    sb = sb > 1 ? 1 : sb < -1 ? -1 : sb;
    cand[0][1] = asin(sb) / DEG;
    cand[0][0] = atan2(-s * M[j][k], M[k][k]) / DEG;
    cand[0][2] = atan2(-s * M[i][j], M[i][i]) / DEG;
    /* the same rotation the other way round the middle axis */
    cand[1][0] = cand[0][0] + 180, cand[1][1] = 180 - cand[0][1], cand[1][2] = cand[0][2] + 180;
    for (m = 0; m < 2; m++) {
        cost[m] = 0;
        for (n = 0; n < 3; n++) {
            cand[m][n] = near_turn(cand[m][n], near[n]);
            cost[m] += fabs(cand[m][n] - near[n]);
        }
    }
    m = cost[1] < cost[0];
    for (n = 0; n < 3; n++)
        deg[n] = cand[m][n];
}
