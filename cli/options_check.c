/*
 * options_check.c - the options together: what needs what, what excludes
 * what (every check that needs no file). 0, or EXIT_USAGE after a message.
 */
#define _POSIX_C_SOURCE 200809L
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "options.h"

/* The options together: what needs what, what excludes what. 0, or
 * EXIT_USAGE after a message. */
int options_check_combinations(options *o, char **pos, int npos)
{
    int i;
    if (o->list_plugins) {
        if (npos > 0 || o->velocity)
            return options_usage_error("--list-plugins takes no other arguments");
        return 0;
    }
    /* --length or --duration alone: the constant speed that fits */
    if (!o->velocity && !o->plug.spec && (o->length >= 0 || o->duration >= 0))
        o->velocity = "1";
    if (!o->velocity && !o->plug.spec)
        return options_usage_error("no velocity: give -v FILE or -v NUMBER (or --semitones N, or "
                           "--duration alone)");
    if (o->warp && o->velocity && parse_real(o->velocity, &(double){ 0 }) &&
        access(o->velocity, F_OK) != 0)
        return options_usage_error("-m warp takes a file of warp keys (OUTPUT_TIME SOURCE_TIME "
                           "lines), not a number: -v %s is a speed (-m output)", o->velocity);
    if (o->warp && o->keep_ends)
        return options_usage_error("--keep-ends with -m warp: the keys say where the output ends");
    if (o->velocity) {
        /* a bad number is a usage error (exit 2); a missing file waits for
         * the run, as a missing input does */
        char msg[512];
        if (velocity_arg_check(o->velocity, o->mode, msg, sizeof msg) < 0)
            return options_usage_error("%s", msg);
    }
    if (o->plug.n_params && !o->plug.spec)
        return options_usage_error("--param is for --plugin");
    if (o->out_rate > 0 && o->plot_file)
        return options_usage_error("--plot with --out-rate: the picture's axes are the input's rate");
    if (o->out_rate > 0 && (o->mode == RP_MODE_OUTPUT || o->plug.spec))
        return options_usage_error("--out-rate is for source and paper mode%s", o->plug.spec
                           ? ", not --plugin" : ": an output-mode curve or warp is drawn over "
                           "the output's own time");
    if (o->lfo.depth > 0 && o->plug.spec)
        return options_usage_error("--lfo is for the built-in map, not --plugin");
    if (o->lfo.depth > 0 && o->n_companions)
        return options_usage_error("--retime-%s with --lfo: companion times follow the curve, not the "
                           "LFO's wobble (run them without --lfo)",
                           o->companions[0].labels ? "labels" : "times");
    if (o->plug.spec && (o->regions || o->map_file || o->plot_file))
        return options_usage_error("--%s needs the built-in map, not --plugin",
                           o->regions ? "regions" : o->map_file ? "map" : "plot");
    if (o->want.enc == ENC_FLOAT && o->want.bits && o->want.bits != 32 && o->want.bits != 64)
        return options_usage_error("-e float -b %d: float samples are 32 or 64 bits", o->want.bits);
    if (o->want.enc == ENC_UNSIGNED && o->want.bits && o->want.bits != 8)
        return options_usage_error("-e unsigned -b %d: unsigned samples are 8 bits (libsndfile's only "
                           "unsigned type)", o->want.bits);
    if (o->want.enc == ENC_SIGNED && o->want.bits == 64)
        return options_usage_error("-e signed -b 64: signed samples are 8 to 32 bits; 64 are float");
    if (o->jobs > 1 && o->plug.spec)
        return options_usage_error("-j is for the built-in map, not --plugin");
    if (o->range.set && (o->plug.spec || o->regions || o->map_file || o->plot_file))
        return options_usage_error("--range writes part of the output; --%s is about the whole run",
                           o->plug.spec ? "plugin" : o->regions ? "regions"
                           : o->map_file ? "map" : "plot");
    if (o->plot_channel && !o->plot_file)
        return options_usage_error("--plot-channel is for --plot");
    if (o->plot_file && o->map_file && !strcmp(o->plot_file, "-") && !strcmp(o->map_file, "-"))
        return options_usage_error("--plot - and --map - both go to stdout: choose one");
    if (o->plug.spec && o->n_companions)
        return options_usage_error("--retime-labels and --retime-times need the built-in map, not "
                           "--plugin");
    if (o->plug.spec && o->duration >= 0)
        return options_usage_error("--duration is not a plugin parameter: use --length");
    o->n_inputs = npos;
    o->input = npos > 0 ? pos[0] : NULL;
    o->output = npos > 1 ? pos[1] : NULL;
    if (!o->input)
        return options_usage_error("no INPUT");
    if (o->out_dir) {
        /* the batch form: every argument is an input */
        for (i = 0; i < npos; i++)
            if (!strcmp(pos[i], "-"))
                return options_usage_error("-o DIR takes input files, not stdin");
        if (npos > MAX_INPUTS)
            return options_usage_error("more than %d inputs: split the batch", MAX_INPUTS);
        if (o->regions || o->map_file || o->plot_file)
            return options_usage_error("--%s writes one %s: run it on each input, not with -o",
                               o->regions ? "regions" : o->map_file ? "map" : "plot",
                               o->plot_file && !o->regions && !o->map_file ? "picture"
                                                                           : "table");
        o->output = NULL;
        for (i = 0; i < o->n_companions; i++)
            if (!strstr(o->companions[i].out, "{}"))
                return options_usage_error("with -o, --retime-%s needs {} in OUT: it stands for each "
                                   "input's name", o->companions[i].labels ? "labels" : "times");
    } else {
        if (npos > 2)
            return options_usage_error("too many arguments: '%s' (several inputs go with -o DIR)",
                               pos[2]);
        if (o->regions && o->output)
            return options_usage_error("--regions writes nothing: give INPUT only");
        if (!o->regions && !o->output && !o->map_file && !o->n_companions && !o->plot_file)
            return options_usage_error("no OUTPUT");
        if (o->plot_file && o->output && !strcmp(o->plot_file, "-") && !strcmp(o->output, "-"))
            return options_usage_error("--plot - and OUTPUT - both go to stdout: choose one");
        if (o->plot_file && o->regions && !strcmp(o->plot_file, "-"))
            return options_usage_error("--plot - and --regions both go to stdout: give --plot a file");
        if (o->map_file && o->output && !strcmp(o->map_file, "-") && !strcmp(o->output, "-"))
            return options_usage_error("--map - and OUTPUT - both go to stdout: choose one");
    }
    if (o->keep_ends && o->no_keep_ends)
        return options_usage_error("--keep-ends and --no-keep-ends: choose one");
    if (o->mode == RP_MODE_OUTPUT && o->keep_ends)
        return options_usage_error("--keep-ends is for source and paper mode: in output mode the curve "
                           "says where the output ends (or --length does)");
    if (o->length >= 0 && o->duration >= 0)
        return options_usage_error("--length and --duration both give the length: choose one");
    if (o->ro.channels && !o->ro.raw)
        return options_usage_error("--channels is for raw input (--raw)");
    if (o->ro.raw && (o->ro.rate <= 0 || o->ro.channels <= 0))
        return options_usage_error("--raw needs --rate and --channels");
    if (o->output && strcmp(o->output, "-")) {
        struct stat st;
        if (stat(o->output, &st) == 0 && S_ISDIR(st.st_mode))
            return options_usage_error("%s is a directory: name the output file, or give -o DIR "
                                       "to write each input there under its own name", o->output);
    }
    if ((o->output && strcmp(o->output, "-")) || o->type) {
        /* what the name or -t says is known now: a usage error if wrong */
        fmt_spec spec;
        const char *why;
        const char *name = o->output ? o->output : o->type;
        if (!o->type && fmt_from_name(o->output, &spec) < 0)
            return options_usage_error("%s: cannot tell the output format from the name: give -t TYPE",
                               o->output);
        if (o->type)
            fmt_from_type(o->type, &spec);
        if ((why = output_choice_refusal(&o->want, &spec)))
            return options_usage_error("%s: %s", name, why);
    }
    return 0;
}
