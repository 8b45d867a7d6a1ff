/*
 * cli.h - what the parts of the `reparam` command share, by area, each in
 * its own header (a file that needs one area includes that one):
 *
 *   diag.h       diagnostics (stderr only) and the leaf file helpers
 *   formats.h    readers, writers, the formats' kinds, the output format
 *   outfile.h    the size guard, file identity, the safe output file
 *   run.h        the pump, output mode, companions, reports, plugins,
 *                the progress bar
 */
#ifndef RPI_CLI_H
#define RPI_CLI_H

#include "diag.h"
#include "formats.h"
#include "outfile.h"
#include "run.h"

#endif
