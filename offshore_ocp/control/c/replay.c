/* Replays a recorded input sequence through the generated MPC step and prints the
 * commands, one line per sample; the phases' times go to stderr.
 *
 *     ./replay RECORD > commands.txt
 *
 * RECORD (written by `ocp simulate ... --record`): a first line
 *     # offshore_ocp mpc record nx nd N nu steps
 * then one line per sample: x_hat (nx), the motion over the horizon (nd x N, column by
 * column), the command the Python controller applied (nu).
 *
 * Per sample, as on the crane: mpc_prepare on the memory (before the measurement), then
 * mpc_feedback on the measurement (mpc_fallback if the QP solver reports a failure),
 * then mpc_limit, the drives' limiter. The memory (plan, multipliers, motion) is what
 * mpc_feedback returns for the next sample. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "mpc_step.h"
#include "mpc_dims.h"

typedef int (*eval_t)(const casadi_real **, casadi_real **, casadi_int *, casadi_real *, int);
typedef int (*work_t)(casadi_int *, casadi_int *, casadi_int *, casadi_int *);
typedef const casadi_int *(*sparsity_t)(casadi_int);

typedef struct {
    eval_t eval;
    casadi_int *iw;
    casadi_real *w;
    const casadi_real **arg;
    casadi_real **res;
} step_fn;

static casadi_int nnz(const casadi_int *sp) {
    casadi_int nrow = sp[0], ncol = sp[1];
    return sp[2] == 1 ? nrow * ncol : sp[2 + ncol];   /* CasADi's compact form marks dense */
}

static void init_fn(step_fn *f, eval_t eval, work_t work) {
    casadi_int sz_arg, sz_res, sz_iw, sz_w;
    work(&sz_arg, &sz_res, &sz_iw, &sz_w);
    f->eval = eval;
    f->arg = malloc((sz_arg > 16 ? sz_arg : 16) * sizeof(casadi_real *));
    f->res = malloc((sz_res > 16 ? sz_res : 16) * sizeof(casadi_real *));
    f->iw = malloc((sz_iw > 0 ? sz_iw : 1) * sizeof(casadi_int));
    f->w = malloc((sz_w > 0 ? sz_w : 1) * sizeof(casadi_real));
}

static double *vec(sparsity_t sp, casadi_int i) {
    return calloc(nnz(sp(i)) > 0 ? nnz(sp(i)) : 1, sizeof(double));
}

static double now_us(void) {
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return t.tv_sec * 1e6 + t.tv_nsec * 1e-3;
}

static int compare(const void *a, const void *b) {
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static void report(const char *name, double *t, int n) {
    qsort(t, n, sizeof(double), compare);
    int p99 = (int)ceil(0.99 * n) - 1;
    fprintf(stderr, "%s: median %.1f us, p99 %.1f us, max %.1f us\n", name, t[n / 2], t[p99 < 0 ? 0 : p99], t[n - 1]);
}

int main(int argc, char **argv) {
    if (argc != 2) {
        fprintf(stderr, "usage: %s RECORD\n", argv[0]);
        return 2;
    }
    FILE *in = fopen(argv[1], "r");
    if (!in) {
        fprintf(stderr, "replay: %s: cannot be read\n", argv[1]);
        return 2;
    }
    int nx, nd, n, nu, steps;
    if (fscanf(in, "# offshore_ocp mpc record %d %d %d %d %d", &nx, &nd, &n, &nu, &steps) != 5) {
        fprintf(stderr, "replay: %s: not an offshore_ocp mpc record\n", argv[1]);
        return 2;
    }
    if (nx != MPC_NX || nd != MPC_ND || n != MPC_N || nu != MPC_NU) {
        fprintf(stderr, "replay: %s: recorded for nx %d nd %d N %d nu %d, the controller has %d %d %d %d\n",
                argv[1], nx, nd, n, nu, MPC_NX, MPC_ND, MPC_N, MPC_NU);
        return 2;
    }
    step_fn start, prepare, feedback, fallback, limit;
    init_fn(&start, mpc_start, mpc_start_work);
    init_fn(&prepare, mpc_prepare, mpc_prepare_work);
    init_fn(&feedback, mpc_feedback, mpc_feedback_work);
    init_fn(&fallback, mpc_fallback, mpc_fallback_work);
    init_fn(&limit, mpc_limit, mpc_limit_work);

    static const double pf[MPC_NF > 0 ? MPC_NF : 1] = MPC_FIXED_VALUES;
    double x_hat[MPC_NX], D[MPC_ND * MPC_N], u_python[MPC_NU], command[MPC_NU];
    double *w = vec(mpc_start_sparsity_out, 0), *lam_x = calloc(MPC_NW, sizeof(double));
    double *lam_a = calloc(MPC_N * MPC_NX, sizeof(double)), *d_bar = calloc(MPC_ND * MPC_N, sizeof(double));
    int n_prepared = (int)mpc_prepare_n_out();
    double **prepared = malloc(n_prepared * sizeof(double *));
    for (int i = 0; i < n_prepared; ++i) prepared[i] = vec(mpc_prepare_sparsity_out, i);
    double u[MPC_NU], ok, *w_now = calloc(MPC_NW, sizeof(double));
    double *t_prepare = malloc(steps * sizeof(double)), *t_feedback = malloc(steps * sizeof(double));
    double worst = 0.0;
    int failed = 0, mem_f = mpc_feedback_checkout();

    for (int k = 0; k < steps; ++k) {
        for (int i = 0; i < MPC_NX; ++i) if (fscanf(in, "%lf", &x_hat[i]) != 1) goto short_record;
        for (int i = 0; i < MPC_ND * MPC_N; ++i) if (fscanf(in, "%lf", &D[i]) != 1) goto short_record;
        for (int i = 0; i < MPC_NU; ++i) if (fscanf(in, "%lf", &u_python[i]) != 1) goto short_record;
        if (k == 0) {                                  /* the first plan: a rollout at rest */
            start.arg[0] = x_hat; start.arg[1] = D; start.arg[2] = pf; start.res[0] = w;
            start.eval(start.arg, start.res, start.iw, start.w, 0);
            memcpy(d_bar, D, sizeof D);
        }
        double t0 = now_us();
        prepare.arg[0] = w; prepare.arg[1] = d_bar; prepare.arg[2] = pf;
        for (int i = 0; i < n_prepared; ++i) prepare.res[i] = prepared[i];
        prepare.eval(prepare.arg, prepare.res, prepare.iw, prepare.w, 0);
        double t1 = now_us();
        /* the memory is overwritten in place: the outputs are written after the inputs are read */
        static double w_in[MPC_NW], lx_in[MPC_NW], la_in[MPC_N * MPC_NX], d_in[MPC_ND * MPC_N];
        memcpy(w_in, w, sizeof w_in); memcpy(lx_in, lam_x, sizeof lx_in); memcpy(la_in, lam_a, sizeof la_in);
        memcpy(d_in, d_bar, sizeof d_in);
        const double *fb_in[6] = {x_hat, D, w_in, lx_in, la_in, d_in};
        double *outs[7] = {u, &ok, w_now, w, lam_x, lam_a, d_bar};
        for (int i = 0; i < 6; ++i) feedback.arg[i] = fb_in[i];
        for (int i = 0; i < n_prepared; ++i) feedback.arg[6 + i] = prepared[i];
        for (int i = 0; i < 7; ++i) feedback.res[i] = outs[i];
        if (feedback.eval(feedback.arg, feedback.res, feedback.iw, feedback.w, mem_f)) {
            const double *fa_in[4] = {w_in, lx_in, la_in, D};
            for (int i = 0; i < 4; ++i) fallback.arg[i] = fa_in[i];
            for (int i = 0; i < 7; ++i) fallback.res[i] = outs[i];
            fallback.eval(fallback.arg, fallback.res, fallback.iw, fallback.w, 0);
        }
        if (ok == 0.0) ++failed;
        limit.arg[0] = x_hat; limit.arg[1] = u; limit.res[0] = command;
        limit.eval(limit.arg, limit.res, limit.iw, limit.w, 0);
        double t2 = now_us();
        t_prepare[k] = t1 - t0;
        t_feedback[k] = t2 - t1;
        for (int i = 0; i < MPC_NU; ++i) {
            printf(i ? " %.17g" : "%.17g", command[i]);
            double e = fabs(command[i] - u_python[i]);
            worst = e > worst ? e : worst;
        }
        printf("\n");
    }
    mpc_feedback_release(mem_f);
    fprintf(stderr, "%d samples, %d QP failures, largest |command - recorded command| %.3g\n", steps, failed, worst);
    report("preparation", t_prepare, steps);
    report("feedback", t_feedback, steps);
    return 0;

short_record:
    fprintf(stderr, "replay: %s: the record ends before its %d samples\n", argv[1], steps);
    return 2;
}
