/* SPDX-License-Identifier: MIT */
/*
 * kcsteer._kcsteer: the analyses of one design — the budget, a metric, the 2-DOF dynamics,
 * the steering curves and the steady-state sweep. Names carry their units as in the command
 * line's JSON; arrays are float64 columns, one value per point.
 */
#include "kcsteer_priv.h"

#include <math.h>
#include <stddef.h>
#include <string.h>

#define DEG_PER_G(x) ((x) * KCS_DEG_PER_RAD * KCS_G_MPS2)

/* A value that may not exist: None rather than NaN in a dict of scalars. */
static int put_maybe(PyObject *dict, const char *key, double v)
{
    if (isfinite(v))
        return kcs_py_set_num(dict, key, v);
    Py_INCREF(Py_None);
    return kcs_py_set(dict, key, Py_None);
}

static PyObject *terms_list(const double *front, const double *rear, size_t n,
                            const char *(*name)(int))
{
    PyObject *list = PyList_New(0);
    for (size_t r = 0; list && r < n; r++) {
        PyObject *t = Py_BuildValue("{s:s,s:d,s:d}", "name", name((int)r), "front_deg_per_g",
                                    DEG_PER_G(front[r]), "rear_deg_per_g", DEG_PER_G(rear[r]));
        if (!t || PyList_Append(list, t) < 0)
            Py_CLEAR(list);
        Py_XDECREF(t);
    }
    return list;
}

static const char *row_name(int r)
{
    return kcs_budget_row_name((kcs_budget_row)r);
}

static const char *trow_name(int r)
{
    return kcs_traction_row_name((kcs_traction_row)r);
}

static PyObject *budget_dict(const kcs_budget *b, const kcs_vehicle *v)
{
    PyObject *d = PyDict_New();
    if (!d)
        return NULL;
    int bad = kcs_py_set_num(d, "reference_ay_g", b->reference_ay_mps2 / KCS_G_MPS2) ||
              kcs_py_set_num(d, "longitudinal_accel_g", b->longitudinal_accel_mps2 / KCS_G_MPS2) ||
              kcs_py_set_num(d, "K_deg_per_g", DEG_PER_G(b->k_rad_per_mps2)) ||
              kcs_py_set_num(d, "K_rad_per_mps2", b->k_rad_per_mps2) ||
              kcs_py_set_num(d, "Df_deg_per_g", DEG_PER_G(b->df_rad_per_mps2)) ||
              kcs_py_set_num(d, "Dr_deg_per_g", DEG_PER_G(b->dr_rad_per_mps2)) ||
              put_maybe(d, "characteristic_speed_mps", b->characteristic_speed_mps) ||
              put_maybe(d, "critical_speed_mps", b->critical_speed_mps) ||
              kcs_py_set_num(d, "static_margin", b->static_margin) ||
              kcs_py_set_num(d, "stability_margin_Nm_per_rad", b->stability_margin_nm_per_rad) ||
              kcs_py_set_num(d, "neutral_steer_point_behind_front_axle_m", b->neutral_steer_point_m) ||
              kcs_py_set_num(d, "neutral_steer_point_behind_cg_m", b->neutral_steer_point_m - v->a_m) ||
              kcs_py_set_num(d, "front_effective_cornering_stiffness_N_per_rad",
                             b->front_axle.effective_stiffness_n_per_rad) ||
              kcs_py_set_num(d, "rear_effective_cornering_stiffness_N_per_rad",
                             b->rear_axle.effective_stiffness_n_per_rad) ||
              kcs_py_set_num(d, "roll_gradient_deg_per_g", DEG_PER_G(b->roll_gradient_rad_per_mps2)) ||
              kcs_py_set_num(d, "steering_stiffness_Nm_per_rad", b->steering_stiffness_nm_per_rad) ||
              kcs_py_set(d, "steering_compliance_in_kc", PyBool_FromLong(b->steering_compliance_skipped)) ||
              kcs_py_set_num(d, "speed_mps", b->speed_mps) ||
              kcs_py_set(d, "terms", terms_list(b->front, b->rear, KCS_ROW_COUNT, row_name)) ||
              kcs_py_set(d, "traction_terms",
                         b->longitudinal_accel_mps2 != 0.0
                             ? terms_list(b->traction_front, b->traction_rear,
                                          kcs_traction_row_count(v, b->longitudinal_accel_mps2),
                                          trow_name)
                             : PyList_New(0));
    if (bad)
        Py_CLEAR(d);
    return d;
}

static int finite_arg(double x, const char *what)
{
    if (isfinite(x))
        return 0;
    PyErr_Format(kcs_py_error, "%s must be finite", what);
    return -1;
}

PyObject *kcs_py_budget(PyObject *self, PyObject *args, PyObject *kw)
{
    static char *kwl[] = {"ay_mps2", "ax_mps2", "speed", NULL};
    double ay = 0.0, ax = 0.0, speed = KCS_REFERENCE_SPEED_MPS;
    PyObject *speed_obj = NULL;
    if (!PyArg_ParseTupleAndKeywords(args, kw, "|ddO", kwl, &ay, &ax, &speed_obj))
        return NULL;
    if (finite_arg(ay, "ay") < 0 || finite_arg(ax, "ax") < 0 ||
        (speed_obj && speed_obj != Py_None && kcs_py_speed(&speed, speed_obj, "speed") < 0))
        return NULL;
    if (ay < 0.0) {
        PyErr_SetString(kcs_py_error, "ay must be >= 0 (the budget is symmetric in the turn direction)");
        return NULL;
    }
    kcs_py_design *o = (kcs_py_design *)self;
    kcs_budget b;
    kcs_error e = {0};
    /* As `kcsteer budget --ax` (docs/traction.md, "Reconciliation"). */
    int rc = kcs_reconcile_budget_ax(&b, o->vehicle, ay, ax, speed, &e);
    if (rc != KCS_OK)
        return kcs_py_raise(&e, o->design);
    return budget_dict(&b, o->vehicle);
}

PyObject *kcs_py_metric(PyObject *self, PyObject *args, PyObject *kw)
{
    static char *kwl[] = {"name", "ay_mps2", "ax_mps2", "speed", NULL};
    const char *name;
    kcs_metric_args ma = {.ay_mps2 = 0.0};
    PyObject *speed_obj = NULL;
    if (!PyArg_ParseTupleAndKeywords(args, kw, "s|ddO", kwl, &name, &ma.ay_mps2, &ma.ax_mps2, &speed_obj))
        return NULL;
    if (speed_obj && speed_obj != Py_None && kcs_py_speed(&ma.speed_mps, speed_obj, "speed") < 0)
        return NULL;
    const kcs_metric *m;
    kcs_error e = {0};
    if (kcs_metric_lookup(&m, name, &e) != KCS_OK) {
        PyErr_SetString(PyExc_KeyError, e.message);
        return NULL;
    }
    kcs_py_design *o = (kcs_py_design *)self;
    double x;
    if (kcs_metric_eval(&x, m, o->vehicle, &ma, &e) != KCS_OK)
        return kcs_py_raise(&e, o->design);
    return PyFloat_FromDouble(x);
}

/* ---- 2-DOF dynamics ------------------------------------------------------------------------ */

typedef struct dyn_row {
    double speed, re0, im0, re1, im1, fn, fd, zeta, r, ay, curv, beta, stable;
} dyn_row;

PyObject *kcs_py_dynamics(PyObject *self, PyObject *args, PyObject *kw)
{
    static char *kwl[] = {"speeds", NULL};
    PyObject *speeds_obj;
    if (!PyArg_ParseTupleAndKeywords(args, kw, "O", kwl, &speeds_obj))
        return NULL;
    PyObject *seq = PySequence_Fast(speeds_obj, "speeds must be a sequence of speeds (m/s or text with a unit)");
    if (!seq)
        return NULL;
    Py_ssize_t n = PySequence_Fast_GET_SIZE(seq);
    dyn_row *rows = calloc(n ? (size_t)n : 1, sizeof *rows);
    if (!rows) {
        Py_DECREF(seq);
        return PyErr_NoMemory();
    }
    PyObject *result = NULL;
    for (Py_ssize_t k = 0; k < n; k++) {
        if (kcs_py_speed(&rows[k].speed, PySequence_Fast_GET_ITEM(seq, k), "speeds") < 0)
            goto done;
        if (!(rows[k].speed > 0.0)) {
            PyErr_SetString(kcs_py_error, "speeds must be > 0 m/s");
            goto done;
        }
    }
    kcs_py_design *o = (kcs_py_design *)self;
    kcs_budget b;
    kcs_bicycle bike;
    kcs_error e = {0};
    if (kcs_budget_compute(&b, o->vehicle, 0.0, &e) != KCS_OK) {
        kcs_py_raise(&e, o->design);
        goto done;
    }
    kcs_budget_bicycle(&bike, o->vehicle, &b);
    for (Py_ssize_t k = 0; k < n; k++) {
        kcs_modes md;
        kcs_gains g;
        kcs_bicycle_modes(&md, &bike, rows[k].speed);
        kcs_bicycle_gains(&g, &bike, rows[k].speed);
        dyn_row *r = &rows[k];
        r->re0 = md.eig_re[0];
        r->im0 = md.eig_im[0];
        r->re1 = md.eig_re[1];
        r->im1 = md.eig_im[1];
        r->fn = md.natural_frequency_hz;
        r->fd = md.damped_frequency_hz;
        r->zeta = md.damping_ratio;
        r->r = g.yaw_rate_gain_per_s;
        r->ay = g.lateral_acceleration_gain_mps2_per_rad;
        r->curv = g.curvature_gain_per_m_rad;
        r->beta = g.sideslip_gain;
        r->stable = md.stable;
    }
    static const kcs_py_column cols[] = {
        {"speed_mps", offsetof(dyn_row, speed)},
        {"eigenvalue_1_re_per_s", offsetof(dyn_row, re0)},
        {"eigenvalue_1_im_per_s", offsetof(dyn_row, im0)},
        {"eigenvalue_2_re_per_s", offsetof(dyn_row, re1)},
        {"eigenvalue_2_im_per_s", offsetof(dyn_row, im1)},
        {"natural_frequency_hz", offsetof(dyn_row, fn)},
        {"damped_frequency_hz", offsetof(dyn_row, fd)},
        {"damping_ratio", offsetof(dyn_row, zeta)},
        {"yaw_rate_gain_per_s", offsetof(dyn_row, r)},
        {"lateral_acceleration_gain_mps2_per_rad", offsetof(dyn_row, ay)},
        {"curvature_gain_per_m_rad", offsetof(dyn_row, curv)},
        {"sideslip_gain", offsetof(dyn_row, beta)},
        {"stable", offsetof(dyn_row, stable)},
    };
    result = PyDict_New();
    if (result && kcs_py_put_columns(result, rows, sizeof *rows, (size_t)n, cols, sizeof cols / sizeof cols[0]) < 0)
        Py_CLEAR(result);
done:
    free(rows);
    Py_DECREF(seq);
    return result;
}

/* ---- steering curves ----------------------------------------------------------------------- */

PyObject *kcs_py_steering(PyObject *self, PyObject *args, PyObject *kw)
{
    static char *kwl[] = {"speed", "ay_max_mps2", "ay_step_mps2", NULL};
    kcs_steering_curve_opts opt;
    memset(&opt, 0, sizeof opt);
    PyObject *speed_obj = NULL;
    if (!PyArg_ParseTupleAndKeywords(args, kw, "|Odd", kwl, &speed_obj, &opt.ay_max_mps2, &opt.ay_step_mps2))
        return NULL;
    if (speed_obj && speed_obj != Py_None && kcs_py_speed(&opt.speed_mps, speed_obj, "speed") < 0)
        return NULL;
    if (!(opt.ay_max_mps2 >= 0.0) || !(opt.ay_step_mps2 >= 0.0) || !isfinite(opt.ay_max_mps2) ||
        !isfinite(opt.ay_step_mps2)) {
        PyErr_SetString(kcs_py_error, "ay_max and ay_step must be finite and >= 0");
        return NULL;
    }
    kcs_steering_curves *c = kcs_steering_curves_new();
    if (!c)
        return PyErr_NoMemory();
    kcs_py_design *o = (kcs_py_design *)self;
    kcs_error e = {0};
    int rc = kcs_steering_curves_compute(c, o->vehicle, &opt, &e);
    if (rc != KCS_OK) {
        kcs_steering_curves_free(c);
        return kcs_py_raise(&e, o->design);
    }
    const kcs_steering_curve_summary *sum = kcs_steering_curves_summary(c);
    size_t ay_n, valve_n, parking_n;
    const kcs_steering_ay *ays = kcs_steering_curves_ay(c, &ay_n);
    const kcs_valve_sample *vs = kcs_steering_curves_valve(c, &valve_n);
    const kcs_parking_point *ps = kcs_steering_curves_parking(c, &parking_n);
    static const kcs_py_column ay_cols[] = {
        {"ay_mps2", offsetof(kcs_steering_ay, ay_mps2)},
        {"torsion_bar_torque_nm", offsetof(kcs_steering_ay, point.torsion_bar_torque_nm)},
        {"steering_wheel_torque_winding_nm", offsetof(kcs_steering_ay, steering_wheel_torque_winding_nm)},
        {"steering_wheel_torque_returning_nm", offsetof(kcs_steering_ay, steering_wheel_torque_returning_nm)},
        {"assist_pressure_pa", offsetof(kcs_steering_ay, point.assist_pressure_pa)},
        {"rack_force_n", offsetof(kcs_steering_ay, point.rack_force_n)},
        {"road_wheel_angle_rad", offsetof(kcs_steering_ay, road_wheel_angle_rad)},
        {"steering_wheel_angle_rad", offsetof(kcs_steering_ay, steering_wheel_angle_rad)},
        {"torque_gradient_nm_per_mps2", offsetof(kcs_steering_ay, torque_gradient_nm_per_mps2)},
        {"understeer_rad_per_mps2", offsetof(kcs_steering_ay, understeer_rad_per_mps2)},
    };
    static const kcs_py_column valve_cols[] = {
        {"torsion_bar_torque_nm", offsetof(kcs_valve_sample, torsion_bar_torque_nm)},
        {"valve_angle_rad", offsetof(kcs_valve_sample, valve_angle_rad)},
        {"assist_pressure_pa", offsetof(kcs_valve_sample, assist_pressure_pa)},
        {"assist_force_n", offsetof(kcs_valve_sample, assist_force_n)},
        {"manual_force_n", offsetof(kcs_valve_sample, manual_force_n)},
        {"total_force_n", offsetof(kcs_valve_sample, total_force_n)},
    };
    static const kcs_py_column park_cols[] = {
        {"road_wheel_angle_rad", offsetof(kcs_parking_point, road_wheel_angle_rad)},
        {"steering_wheel_angle_rad", offsetof(kcs_parking_point, steering_wheel_angle_rad)},
        {"kingpin_moment_nm", offsetof(kcs_parking_point, kingpin_moment_nm)},
        {"rack_force_n", offsetof(kcs_parking_point, rack_force_n)},
        {"torsion_bar_torque_nm", offsetof(kcs_parking_point, torsion_bar_torque_nm)},
        {"assist_pressure_pa", offsetof(kcs_parking_point, assist_pressure_pa)},
    };
    PyObject *res = PyDict_New(), *ay = PyDict_New(), *valve = PyDict_New(), *park = PyDict_New();
    int bad = !res || !ay || !valve || !park ||
              kcs_py_put_columns(ay, ays, sizeof ays[0], ay_n, ay_cols, sizeof ay_cols / sizeof ay_cols[0]) ||
              kcs_py_put_columns(valve, vs, sizeof vs[0], valve_n, valve_cols,
                          sizeof valve_cols / sizeof valve_cols[0]) ||
              kcs_py_put_columns(park, ps, sizeof ps[0], parking_n, park_cols,
                          sizeof park_cols / sizeof park_cols[0]) ||
              kcs_py_set_num(res, "speed_mps", sum->speed_mps) ||
              kcs_py_set(res, "assisted", PyBool_FromLong(sum->assisted)) ||
              kcs_py_set_num(res, "torque_gradient_0g_nm_per_mps2", sum->torque_gradient_0g_nm_per_mps2) ||
              kcs_py_set_num(res, "torque_gradient_01g_nm_per_mps2", sum->torque_gradient_01g_nm_per_mps2) ||
              kcs_py_set_num(res, "parking_peak_torque_nm", sum->parking_peak_torque_nm) ||
              PyDict_SetItemString(res, "vs_ay", ay) || PyDict_SetItemString(res, "valve", valve) ||
              PyDict_SetItemString(res, "parking", park);
    Py_XDECREF(ay);
    Py_XDECREF(valve);
    Py_XDECREF(park);
    kcs_steering_curves_free(c);
    if (bad)
        Py_CLEAR(res);
    return res;
}
