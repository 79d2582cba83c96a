/* Cross-check host for scripts/cross-check.sh: runs one FMU binary on an
 * FMI cross-check input file and writes every requested Real output.
 *   crosscheck [--me NZ STATES DERIVATIVES] LIB GUID IN.csv OPT_FILE OUT.csv NAME=VR...
 * NAME=VR lists the model's Real inputs and outputs with their value
 * references. The columns of IN.csv after `time` are inputs (each must be in
 * the list); the other listed names are the outputs, written to OUT.csv in
 * the order given. OPT_FILE has the lines `StartTime, x`, `StopTime, x`,
 * `StepSize, x`, `RelTol, x`.
 * At t_k = StartTime + k*StepSize the inputs of the last IN.csv row with
 * time <= t_k are set and held over the step (no input derivatives), then
 * fmi2DoStep(t_k, StepSize). OUT.csv has a header of the names in double
 * quotes (`"time"` first), then a row at StartTime (after initialisation,
 * inputs of the first row set in initialisation mode) and one after each
 * step, values as "%.17g" so equal text means equal bits.
 * With --me the FMU is instantiated for Model Exchange instead (NZ event
 * indicators, STATES and DERIVATIVES the comma-separated value references
 * of the continuous states and their derivatives, as scripts/fmu-roles.sh's
 * me_roles prints them) and integrated by me_host.h's ROS2 in steps of at
 * most StepSize/ME_SUBSTEPS, graded after each t_k; the inputs are set
 * and held the same way, so that the result is the Co-Simulation one but
 * for the integration error of each.
 * Exits non-zero, naming the call, on any status other than fmi2OK, and on
 * any message the FMU logs with a status other than fmi2OK (logging is on;
 * CROSSCHECK_VERBOSE=1 prints the fmi2OK messages too). */
#include "fmu_lib.h"
#include "me_host.h"
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define MAXCOL 64
#ifndef ME_SUBSTEPS
#define ME_SUBSTEPS 200
#endif
static int logged_problems;

static void logger(void *env, const char *name, int status, const char *cat, const char *msg, ...) {
    (void)env;
    if (status != 0 || getenv("CROSSCHECK_VERBOSE")) fprintf(stderr, "[%s status %d %s] %s\n", name, status, cat, msg);
    if (status != 0) logged_problems++;
}

static void die(const char *what, const char *detail) {
    fprintf(stderr, "crosscheck: %s%s%s\n", what, detail ? ": " : "", detail ? detail : "");
    exit(1);
}

static const char *status_name(int s) {
    static const char *names[] = {"fmi2OK", "fmi2Warning", "fmi2Discard", "fmi2Error", "fmi2Fatal", "fmi2Pending"};
    return s >= 0 && s <= 5 ? names[s] : "unknown status";
}
#define CHECK(fn, call) do { int s_ = (call); if (s_ != 0) { fprintf(stderr, "crosscheck: %s -> %s (%d), communication point t = %.9g\n", fn, status_name(s_), s_, t); exit(1); } } while (0)

/* Splits a CSV line in place into at most MAXCOL fields, as RFC 4180 (the
 * FMI cross-check rules' CSV) has them: a field in double quotes may hold
 * commas, and "" in it is one quote. Spaces around a field are dropped (an
 * .opt line is "StartTime, 0.0"). Returns the number of fields. */
static int split(char *line, char **field) {
    char *p = line;
    int n = 0;
    line[strcspn(line, "\r\n")] = '\0';
    if (!*p) return 0;
    for (;;) {
        while (*p == ' ') p++;
        char *w = field[n] = p;
        if (*p == '"') {
            for (p++; *p; p++) {
                if (*p == '"' && *++p != '"') break; /* the closing quote */
                *w++ = *p;
            }
            while (*p == ' ') p++;
        } else {
            while (*p && *p != ',') *w++ = *p++;
            while (w > field[n] && w[-1] == ' ') w--;
        }
        char sep = *p;
        *w = '\0';
        if (++n == MAXCOL || sep != ',') return n;
        p++;
    }
}

/* A header field: the name in double quotes, a quote in it doubled. */
static void put_name(FILE *out, const char *name) {
    fputc('"', out);
    for (const char *c = name; *c; c++) {
        if (*c == '"') fputc('"', out);
        fputc(*c, out);
    }
    fputc('"', out);
}

static double number(const char *s, const char *where) {
    char *end;
    double x = strtod(s, &end);
    if (end == s || *end) die("not a number in", where);
    return x;
}

int main(int argc, char **argv) {
    me_model me;
    const int model_exchange = argc > 1 && !strcmp(argv[1], "--me");
    if (model_exchange) {
        if (argc < 5 || !me_parse(&me, argv[2], argv[3], argv[4])) die("--me takes NZ STATES DERIVATIVES", NULL);
        argc -= 4;
        argv += 4;
    }
    if (argc < 7) { fprintf(stderr, "usage: crosscheck [--me NZ STATES DERIVATIVES] LIB GUID IN.csv OPT_FILE OUT.csv NAME=VR...\n"); return 2; }
    double t = 0.0, start = NAN, stop = NAN, h = NAN, rtol = NAN;
    char line[8192], *f[MAXCOL];

    FILE *opt = fopen(argv[4], "r");
    if (!opt) die("cannot open", argv[4]);
    while (fgets(line, sizeof line, opt)) {
        if (split(line, f) != 2) continue;
        double x = number(f[1], argv[4]);
        if (!strcmp(f[0], "StartTime")) start = x;
        else if (!strcmp(f[0], "StopTime")) stop = x;
        else if (!strcmp(f[0], "StepSize")) h = x;
        else if (!strcmp(f[0], "RelTol")) rtol = x;
    }
    fclose(opt);
    if (isnan(start) || isnan(stop) || !(h > 0) || isnan(rtol)) die("StartTime, StopTime, StepSize > 0 and RelTol needed in", argv[4]);

    /* NAME=VR list */
    int nvar = argc - 6;
    char *name[MAXCOL];
    vref vr[MAXCOL];
    if (nvar > MAXCOL) die("too many variables", NULL);
    for (int i = 0; i < nvar; i++) {
        char *eq = strrchr(argv[6 + i], '='); /* a name may hold '=', a VR not */
        if (!eq) die("expected NAME=VR, got", argv[6 + i]);
        *eq = '\0';
        name[i] = argv[6 + i];
        vr[i] = (vref)strtoul(eq + 1, NULL, 10);
    }

    /* IN.csv: header, then rows of time and inputs */
    FILE *in = fopen(argv[3], "r");
    if (!in || !fgets(line, sizeof line, in)) die("cannot read", argv[3]);
    int ncol = split(line, f), nin = ncol - 1;
    if (nin < 1 || strcmp(f[0], "time")) die("first column must be time in", argv[3]);
    vref in_vr[MAXCOL];
    int is_input[MAXCOL] = {0};
    for (int j = 0; j < nin; j++) {
        int i = 0;
        while (i < nvar && strcmp(name[i], f[1 + j])) i++;
        if (i == nvar) die("input column not in the NAME=VR list", f[1 + j]);
        in_vr[j] = vr[i];
        is_input[i] = 1;
    }
    vref out_vr[MAXCOL];
    const char *out_name[MAXCOL];
    int nout = 0;
    for (int i = 0; i < nvar; i++)
        if (!is_input[i]) { out_vr[nout] = vr[i]; out_name[nout++] = name[i]; }
    size_t nrow = 0, cap = 1024;
    double *rows = malloc(cap * ncol * sizeof *rows);
    while (fgets(line, sizeof line, in)) {
        if (strspn(line, " \r\n") == strlen(line)) continue;
        if (split(line, f) != ncol) die("wrong number of columns in", argv[3]);
        if (nrow == cap) rows = realloc(rows, (cap *= 2) * ncol * sizeof *rows);
        for (int j = 0; j < ncol; j++) rows[nrow * ncol + j] = number(f[j], argv[3]);
        nrow++;
    }
    fclose(in);
    if (!nrow || rows[0] > start) die("no input row at StartTime in", argv[3]);

    if (!fmu_lib_open(argv[1])) return 2;
    const fmi2_api fmi = fmu_api();

    FILE *out = fopen(argv[5], "wb"); /* "\n" line ends on every platform */
    if (!out) die("cannot write", argv[5]);
    put_name(out, "time");
    for (int i = 0; i < nout; i++) {
        fputc(',', out);
        put_name(out, out_name[i]);
    }
    fputc('\n', out);

    callbacks cb = {logger, NULL, NULL, NULL, NULL};
    comp c = fmi.instantiate("crosscheck", model_exchange ? 0 : 1, argv[2], NULL, &cb, 0, 1);
    if (!c) die("fmi2Instantiate failed", NULL);
    long n = lround((stop - start) / h);
    size_t row = 0; /* last row with time <= t_k (a small slack for decimal times) */
    double y[MAXCOL];
    t = start;
    CHECK("fmi2SetupExperiment", fmi.setup(c, 1, rtol, start, 1, stop));
    CHECK("fmi2EnterInitializationMode", fmi.enter_init(c));
    for (long k = 0; k <= n; k++) {
        t = start + (double)k * h;
        while (row + 1 < nrow && rows[(row + 1) * ncol] <= t + 1e-6 * h) row++;
        if (k == 0) {
            CHECK("fmi2SetReal", fmi.set_real(c, in_vr, (size_t)nin, &rows[row * ncol + 1]));
            CHECK("fmi2ExitInitializationMode", fmi.exit_init(c));
            if (model_exchange) {
                me_settle(&fmi, c);
                me_start(&fmi, c, &me);
            }
        } else if (model_exchange) {
            me_interval(&fmi, c, &me, start + (double)(k - 1) * h, h, ME_SUBSTEPS);
            if (me_failures) die("a Model Exchange call failed (above)", NULL);
        } else {
            t = start + (double)(k - 1) * h; /* the step's start, for a message */
            CHECK("fmi2DoStep", fmi.do_step(c, t, h, 1));
            t = start + (double)k * h;
        }
        CHECK("fmi2GetReal", fmi.get_real(c, out_vr, (size_t)nout, y));
        fprintf(out, "%.17g", t);
        for (int i = 0; i < nout; i++) fprintf(out, ",%.17g", y[i]);
        fprintf(out, "\n");
        if (k < n) CHECK("fmi2SetReal", fmi.set_real(c, in_vr, (size_t)nin, &rows[row * ncol + 1]));
    }
    if (model_exchange && getenv("CROSSCHECK_VERBOSE")) fprintf(stderr, "crosscheck: %d events\n", me.events);
    CHECK("fmi2Terminate", fmi.terminate(c));
    fmi.free_instance(c);
    fmu_lib_close();
    free(rows);
    if (fclose(out)) die("cannot write", argv[5]);
    if (logged_problems) { fprintf(stderr, "crosscheck: the FMU logged %d message(s) with a non-OK status\n", logged_problems); return 1; }
    return 0;
}
