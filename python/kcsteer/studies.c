/* SPDX-License-Identifier: MIT */
/*
 * kcsteer._kcsteer: the long calls — the steady-state sweep of a design, optimise and
 * explore of a spec. Each runs in a stop window (kcs_py_stop_begin): Ctrl-C sets the
 * library's stop flag, the call ends early and KeyboardInterrupt is raised.
 */
#include "kcsteer_priv.h"

#include <math.h>
#include <stddef.h>
#include <string.h>

/* ---- sweep --------------------------------------------------------------------------------- */

static const kcs_py_column sweep_cols[] = {
    {"ay_mps2", offsetof(kcs_sweep_point, ay_mps2)},
    {"speed_mps", offsetof(kcs_sweep_point, speed_mps)},
    {"radius_m", offsetof(kcs_sweep_point, radius_m)},
    {"steer_rad", offsetof(kcs_sweep_point, steer_rad)},
    {"handling_rad", offsetof(kcs_sweep_point, handling_rad)},
    {"steering_wheel_angle_rad", offsetof(kcs_sweep_point, steering_wheel_angle_rad)},
    {"sideslip_rad", offsetof(kcs_sweep_point, sideslip_rad)},
    {"roll_rad", offsetof(kcs_sweep_point, roll_rad)},
    {"front_slip_rad", offsetof(kcs_sweep_point, slip_rad[0])},
    {"rear_slip_rad", offsetof(kcs_sweep_point, slip_rad[1])},
    {"front_kc_steer_rad", offsetof(kcs_sweep_point, kc_steer_rad[0])},
    {"rear_kc_steer_rad", offsetof(kcs_sweep_point, kc_steer_rad[1])},
    {"front_camber_rad", offsetof(kcs_sweep_point, camber_rad[0])},
    {"rear_camber_rad", offsetof(kcs_sweep_point, camber_rad[1])},
    {"front_axle_force_n", offsetof(kcs_sweep_point, axle_force_n[0])},
    {"rear_axle_force_n", offsetof(kcs_sweep_point, axle_force_n[1])},
    {"k_tangent_rad_per_mps2", offsetof(kcs_sweep_point, k_tangent_rad_per_mps2)},
    {"k_secant_rad_per_mps2", offsetof(kcs_sweep_point, k_secant_rad_per_mps2)},
    {"df_rad_per_mps2", offsetof(kcs_sweep_point, df_rad_per_mps2)},
    {"dr_rad_per_mps2", offsetof(kcs_sweep_point, dr_rad_per_mps2)},
    {"k_rad_per_mps2", offsetof(kcs_sweep_point, k_rad_per_mps2)},
    {"k_numeric_rad_per_mps2", offsetof(kcs_sweep_point, k_numeric_rad_per_mps2)},
    {"residual", offsetof(kcs_sweep_point, residual)},
    {"steering_wheel_torque_nm", offsetof(kcs_sweep_point, steering_wheel_torque_nm)},
};

static int sweep_test(kcs_sweep_test *out, const char *name)
{
    for (int t = KCS_TEST_CONSTANT_RADIUS; t <= KCS_TEST_CONSTANT_STEER; t++)
        if (strcmp(name, kcs_sweep_test_name((kcs_sweep_test)t)) == 0) {
            *out = (kcs_sweep_test)t;
            return 0;
        }
    PyErr_Format(kcs_py_error, "test is constant-radius, constant-speed or constant-steer, not '%s'", name);
    return -1;
}

static PyObject *sweep_result(const kcs_sweep_point *pts, const kcs_sweep_summary *s)
{
    PyObject *d = PyDict_New();
    if (!d)
        return NULL;
    if (kcs_py_put_columns(d, pts, sizeof pts[0], s->n_points, sweep_cols,
                           sizeof sweep_cols / sizeof sweep_cols[0]) < 0) {
        Py_DECREF(d);
        return NULL;
    }
    PyObject *sum = Py_BuildValue("{s:s,s:s,s:i,s:d,s:d,s:s}", "test", kcs_sweep_test_name(s->test),
                                  "stop", kcs_sweep_stop_name(s->stop), "limiting_axle", s->limiting_axle,
                                  "limit_ay_mps2", s->limit_ay_mps2, "max_residual", s->max_residual,
                                  "message", s->message);
    if (kcs_py_set(d, "summary", sum) < 0)
        Py_CLEAR(d);
    return d;
}

PyObject *kcs_py_sweep(PyObject *self, PyObject *args, PyObject *kw)
{
    static char *kwl[] = {"test", "radius_m", "speed", "steering_wheel_angle_rad", "ay_max_mps2",
                          "ay_step_mps2", NULL};
    kcs_sweep_options opt = KCS_SWEEP_OPTIONS_INIT;
    const char *test = "constant-radius";
    PyObject *speed_obj = NULL;
    if (!PyArg_ParseTupleAndKeywords(args, kw, "|sdOddd", kwl, &test, &opt.radius_m, &speed_obj,
                                     &opt.steering_wheel_angle_rad, &opt.ay_max_mps2, &opt.ay_step_mps2))
        return NULL;
    if (sweep_test(&opt.test, test) < 0 ||
        (speed_obj && speed_obj != Py_None && kcs_py_speed(&opt.speed_mps, speed_obj, "speed") < 0))
        return NULL;
    kcs_py_design *o = (kcs_py_design *)self;
    size_t cap = kcs_sweep_capacity(o->vehicle, &opt);
    if (cap == 0 || cap > 1000000) {
        PyErr_SetString(kcs_py_error, "invalid sweep options: radius, speed and ay_max must be > 0 and "
                                      "ay_step > 0 with at most 1e6 points");
        return NULL;
    }
    kcs_sweep_point *pts = malloc(cap * sizeof *pts);
    if (!pts)
        return PyErr_NoMemory();
    kcs_sweep_summary sum;
    kcs_error e = {0};
    kcs_py_stop stop;
    kcs_py_stop_begin(&stop);
    int rc;
    Py_BEGIN_ALLOW_THREADS
    rc = kcs_sweep_compute(pts, cap, &sum, o->vehicle, &opt, &e);
    Py_END_ALLOW_THREADS
    PyObject *r = NULL;
    if (kcs_py_stop_end(&stop))
        r = NULL;
    else if (rc != KCS_OK)
        kcs_py_raise(&e, o->design);
    else
        r = sweep_result(pts, &sum);
    free(pts);
    return r;
}

/* ---- specs --------------------------------------------------------------------------------- */

/* A spec and its base design, checked as the command line does before a run. */
static kcs_spec *spec_load(PyObject *path_obj)
{
    PyObject *bytes = NULL;
    if (!PyUnicode_FSConverter(path_obj, &bytes))
        return NULL;
    kcs_diag_list diags;
    kcs_diag_init(&diags);
    kcs_spec *spec = NULL;
    int rc = kcs_spec_load_file(&spec, PyBytes_AS_STRING(bytes), &diags);
    if (rc != KCS_OK) {
        kcs_py_raise_diags(rc, &diags);
        kcs_spec_free(spec);
        spec = NULL;
    } else {
        kcs_budget b;
        kcs_error e = {0};
        if (kcs_budget_compute(&b, kcs_design_vehicle(spec->base), 0.0, &e) != KCS_OK) {
            kcs_py_raise(&e, spec->base);
            kcs_spec_free(spec);
            spec = NULL;
        }
    }
    kcs_diag_dispose(&diags);
    Py_DECREF(bytes);
    return spec;
}

static PyObject *none_or(double v)
{
    if (isfinite(v))
        return PyFloat_FromDouble(v);
    Py_RETURN_NONE; /* a speed beyond every speed or none at all: no number, as in the JSON */
}

static PyObject *optimise_result(const kcs_target_result *r, const kcs_spec *spec)
{
    PyObject *params = PyList_New(0), *targets = PyList_New(0);
    for (size_t i = 0; params && i < spec->n_free; i++) {
        const kcs_target_param *p = &r->param[i];
        PyObject *t = Py_BuildValue("{s:s,s:s,s:d,s:d,s:d,s:d,s:s}", "path", spec->free[i].path,
                                    "unit", spec->free[i].field.si_unit, "base", p->base, "optimum",
                                    p->optimum, "lower", spec->free[i].lower, "upper", spec->free[i].upper,
                                    "active_bound", p->at_upper ? "upper" : p->at_lower ? "lower" : "");
        if (!t || PyList_Append(params, t) < 0)
            Py_CLEAR(params);
        Py_XDECREF(t);
    }
    for (size_t i = 0; targets && i < spec->n_targets; i++) {
        const kcs_target_outcome *o = &r->target[i];
        const kcs_spec_target *t = &spec->targets[i];
        char want[96];
        kcs_spec_target_range_text(want, sizeof want, t);
        PyObject *d = Py_BuildValue("{s:s,s:s,s:s,s:s,s:N,s:N,s:N,s:N,s:O,s:s}", "metric", t->name,
                                    "unit", t->metric->unit, "wanted", want, "at", t->conditions,
                                    "base", none_or(o->base_value), "achieved", none_or(o->achieved),
                                    "margin", none_or(o->margin), "violation", none_or(o->violation),
                                    "met", o->met ? Py_True : Py_False, "limited_by", o->limited_by);
        if (!d || PyList_Append(targets, d) < 0)
            Py_CLEAR(targets);
        Py_XDECREF(d);
    }
    if (!params || !targets) {
        Py_XDECREF(params);
        Py_XDECREF(targets);
        return NULL;
    }
    return Py_BuildValue("{s:s,s:s,s:O,s:O,s:s,s:n,s:n,s:d,s:N,s:N}", "spec", spec->path, "design",
                         spec->design_path, "met", r->status == KCS_OK ? Py_True : Py_False, "elastic",
                         r->elastic ? Py_True : Py_False, "message", r->message, "iterations",
                         (Py_ssize_t)r->run.iterations, "starts", (Py_ssize_t)r->starts, "objective_value",
                         r->run.objective, "params", params, "targets", targets);
}

PyObject *kcs_py_optimise(PyObject *self, PyObject *args, PyObject *kw)
{
    (void)self;
    static char *kwl[] = {"spec", "starts", "max_iter", NULL};
    PyObject *path;
    Py_ssize_t starts = 1;
    int max_iter = 100;
    if (!PyArg_ParseTupleAndKeywords(args, kw, "O|ni", kwl, &path, &starts, &max_iter))
        return NULL;
    if (starts < 1 || starts > 100000 || max_iter < 1) {
        PyErr_SetString(kcs_py_error, "starts must be 1 to 100000 and max_iter >= 1");
        return NULL;
    }
    kcs_spec *spec = spec_load(path);
    if (!spec)
        return NULL;
    kcs_target_result *res = malloc(sizeof *res);
    if (!res) {
        kcs_spec_free(spec);
        return PyErr_NoMemory();
    }
    kcs_target_result_init(res);
    kcs_target_options opt = KCS_TARGET_OPTIONS_INIT;
    opt.starts = (size_t)starts;
    opt.max_iter = max_iter;
    opt.stop = &kcs_py_stop_flag;
    kcs_error e = {0};
    kcs_py_stop stop;
    kcs_py_stop_begin(&stop);
    /* Ipopt 3.11 is not thread-safe: one solve at a time in the process, other Python
     * threads run meanwhile (and a second optimise waits here, the GIL released). */
    int rc;
    Py_BEGIN_ALLOW_THREADS
    PyThread_acquire_lock(kcs_py_ipopt_lock, WAIT_LOCK);
    rc = kcs_target_optimise(res, spec, &opt, &e);
    PyThread_release_lock(kcs_py_ipopt_lock);
    Py_END_ALLOW_THREADS
    PyObject *r = NULL;
    if (kcs_py_stop_end(&stop) || res->interrupted) {
        if (!PyErr_Occurred())
            PyErr_SetNone(PyExc_KeyboardInterrupt);
    } else if (!res->optimum) {
        if (res->message[0] && !e.message[0])
            snprintf(e.message, sizeof e.message, "%s", res->message);
        e.code = rc;
        kcs_py_raise(&e, spec->base);
    } else {
        r = optimise_result(res, spec);
    }
    kcs_target_result_dispose(res);
    free(res);
    kcs_spec_free(spec);
    return r;
}

/* ---- explore ------------------------------------------------------------------------------- */

static int explore_names(kcs_explore_method *m, kcs_explore_dist *dist, const char *method,
                         const char *dist_name)
{
    static const char *const names[] = {"grid", "sobol", "lhs", "montecarlo"};
    int found = 0;
    for (int i = 0; i < 4; i++)
        if (strcmp(method, names[i]) == 0) {
            *m = (kcs_explore_method)i;
            found = 1;
        }
    if (!found) {
        PyErr_Format(kcs_py_error, "method is grid, sobol, lhs or montecarlo, not '%s'", method);
        return -1;
    }
    if (strcmp(dist_name, "normal") == 0)
        *dist = KCS_EXPLORE_NORMAL;
    else if (strcmp(dist_name, "uniform") == 0)
        *dist = KCS_EXPLORE_UNIFORM;
    else {
        PyErr_Format(kcs_py_error, "distribution is normal or uniform, not '%s'", dist_name);
        return -1;
    }
    return 0;
}

typedef struct explore_run {
    const kcs_explore_plan *plan;
    const kcs_spec *spec;
    kcs_spec_evaluator *ev;
    double *x, *val;
    npy_bool *met;
    int rc;
    kcs_error err;
} explore_run;

/* Every sample of the plan, a block at a time, polling the stop flag between blocks. */
static void explore_loop(explore_run *r)
{
    const size_t nd = r->plan->n_dims, nt = r->spec->n_targets;
    for (uint64_t first = 0; first < r->plan->n_samples; first += KCS_EXPLORE_BLOCK) {
        if (kcs_stop_requested()) {
            r->rc = KCS_EINTR;
            return;
        }
        uint64_t left = r->plan->n_samples - first;
        size_t count = left < KCS_EXPLORE_BLOCK ? (size_t)left : KCS_EXPLORE_BLOCK;
        r->rc = kcs_explore_samples(r->plan, first, count, r->x + first * nd, &r->err);
        if (r->rc != KCS_OK)
            return;
        for (size_t k = 0; k < count; k++) {
            size_t i = (size_t)first + k;
            double *v = r->val + i * nt;
            kcs_spec_eval(v, NULL, r->ev, r->x + i * nd, NULL);
            int ok = 1;
            for (size_t t = 0; t < nt; t++)
                ok &= kcs_explore_margin(&r->spec->targets[t], v[t]) >= 0.0;
            r->met[i] = (npy_bool)ok;
        }
    }
}

static PyObject *explore_names_list(const kcs_spec *spec, int targets)
{
    size_t n = targets ? spec->n_targets : spec->n_free;
    PyObject *l = PyList_New((Py_ssize_t)n);
    for (size_t i = 0; l && i < n; i++) {
        PyObject *s = PyUnicode_FromString(targets ? spec->targets[i].name : spec->free[i].path);
        if (!s) {
            Py_CLEAR(l);
            break;
        }
        PyList_SET_ITEM(l, (Py_ssize_t)i, s);
    }
    return l;
}

PyObject *kcs_py_explore(PyObject *self, PyObject *args, PyObject *kw)
{
    (void)self;
    static char *kwl[] = {"spec", "method", "samples", "seed", "distribution", NULL};
    PyObject *path;
    const char *method = "montecarlo", *dist_name = "normal";
    unsigned long long samples = 1000, seed = 1;
    if (!PyArg_ParseTupleAndKeywords(args, kw, "O|sKKs", kwl, &path, &method, &samples, &seed, &dist_name))
        return NULL;
    kcs_explore_method m;
    kcs_explore_dist dist;
    if (explore_names(&m, &dist, method, dist_name) < 0)
        return NULL;
    kcs_spec *spec = spec_load(path);
    if (!spec)
        return NULL;
    kcs_explore_plan plan;
    explore_run run;
    memset(&run, 0, sizeof run);
    PyObject *xs = NULL, *vals = NULL, *met = NULL, *r = NULL;
    if (kcs_explore_plan_init(&plan, spec, m, dist, samples, seed, &run.err) != KCS_OK) {
        kcs_py_raise(&run.err, NULL);
        goto out;
    }
    if (plan.n_samples > (uint64_t)1e9) {
        PyErr_SetString(kcs_py_error, "explore keeps every sample in memory: at most 1e9 samples");
        goto out;
    }
    npy_intp n = (npy_intp)plan.n_samples;
    xs = kcs_py_matrix(n, (npy_intp)spec->n_free, &run.x);
    vals = kcs_py_matrix(n, (npy_intp)spec->n_targets, &run.val);
    met = PyArray_SimpleNew(1, &n, NPY_BOOL);
    if (!xs || !vals || !met)
        goto out;
    run.met = (npy_bool *)PyArray_DATA((PyArrayObject *)met);
    run.plan = &plan;
    run.spec = spec;
    if (kcs_spec_evaluator_new(&run.ev, spec, NULL, &run.err) != KCS_OK) {
        kcs_py_raise(&run.err, NULL);
        goto out;
    }
    kcs_py_stop stop;
    kcs_py_stop_begin(&stop);
    Py_BEGIN_ALLOW_THREADS
    explore_loop(&run);
    Py_END_ALLOW_THREADS
    if (kcs_py_stop_end(&stop))
        goto out;
    if (run.rc != KCS_OK) {
        kcs_py_raise(&run.err, NULL);
        goto out;
    }
    r = Py_BuildValue("{s:s,s:s,s:s,s:K,s:N,s:N,s:O,s:O,s:O}", "spec", spec->path, "method", method,
                      "distribution", dist_name, "seed", (unsigned long long)seed, "params",
                      explore_names_list(spec, 0), "metrics", explore_names_list(spec, 1), "samples", xs,
                      "values", vals, "met", met);
out:
    kcs_spec_evaluator_free(run.ev);
    Py_XDECREF(xs);
    Py_XDECREF(vals);
    Py_XDECREF(met);
    kcs_spec_free(spec);
    return r;
}
