/*
 * quat.h - Euler angles in a joint's own order to a unit quaternion and
 * back (quat.c).
 */
#ifndef RPI_CHAN_QUAT_H
#define RPI_CHAN_QUAT_H

/* deg[n] about axes[n] ('X', 'Y', 'Z'), applied in that order: q = (w, x,
 * y, z), unit. */
void rpi_quat_from_euler(const double deg[3], const char axes[3], double q[4]);

/* The Euler angles of unit q in the order of axes, in degrees: of the two
 * solutions and all their whole turns, the one nearest `near`. */
void rpi_euler_from_quat(const double q[4], const char axes[3], const double near[3],
                     double deg[3]);

#endif
