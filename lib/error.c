/* error.c - status codes to text. */
#include "reparam.h"

const char *rp_strerror(int code)
{
    switch (code) {
    case RP_OK: return "no error";
    case RP_END: return "end of stream";
    case RP_ERR_NOMEM: return "out of memory";
    case RP_ERR_ARG: return "invalid argument";
    case RP_ERR_SYNTAX: return "syntax error in velocity data";
    case RP_ERR_VALUE: return "value out of range in velocity data";
    case RP_ERR_IO: return "cannot read velocity file";
    case RP_ERR_NEEDS_LENGTH: return "the input length is needed (for % times or a rescale)";
    case RP_ERR_NEEDS_RATE: return "the sample rate is needed (for times in s or ms)";
    case RP_ERR_UNSUPPORTED: return "not available yet";
    case RP_ERR_STATE: return "call out of order: input after the end of input, or an end of "
                              "input taken back (once a call says the input has ended, every "
                              "later call says so too, with no input)";
    case RP_ERR_LENGTH: return "input length differs from the map's";
    case RP_ERR_TYPE: return "sample type differs from the stream's";
    case RP_ERR_INTERNAL: return "internal limit reached";
    default: return "unknown error";
    }
}

const char *rp_version(void)
{
    return RP_VERSION_STRING;
}
