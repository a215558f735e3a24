/* SPDX-License-Identifier: MIT */
/* kcsteer._kcsteer.Design: a loaded design, its fields read and written by path (SI). */
#include "kcsteer_priv.h"

#include <math.h>
#include <string.h>

static void design_dealloc(PyObject *self)
{
    kcs_py_design *o = (kcs_py_design *)self;
    free(o->vehicle);
    kcs_design_free(o->design);
    free(o->name); /* after the design, which borrows it */
    PyObject_Free(self);
}

static PyObject *design_getitem(PyObject *self, PyObject *key)
{
    kcs_field_ref f;
    if (kcs_py_field(&f, key) < 0)
        return NULL;
    return PyFloat_FromDouble(kcs_vehicle_field_get(((kcs_py_design *)self)->vehicle, &f));
}

static int in_range(const kcs_field_ref *f, double x)
{
    if (!isfinite(x))
        return 0;
    if (x == 0.0)
        return 1; /* "not given", as in a design file */
    if (f->lo_open ? !(x > f->lo) : !(x >= f->lo))
        return 0;
    return f->hi_open ? x < f->hi : x <= f->hi;
}

static int design_setitem(PyObject *self, PyObject *key, PyObject *value)
{
    if (!value) {
        PyErr_SetString(PyExc_TypeError, "design fields cannot be deleted");
        return -1;
    }
    kcs_field_ref f;
    if (kcs_py_field(&f, key) < 0)
        return -1;
    double x = PyFloat_AsDouble(value);
    if (x == -1.0 && PyErr_Occurred())
        return -1;
    if (!in_range(&f, x)) {
        PyObject *r = PyFloat_FromDouble(x);
        PyObject *t = r ? PyObject_Repr(r) : NULL;
        if (t)
            PyErr_Format(kcs_py_error, "%s: %U %s is outside its range (%s%s%s)", f.path, t,
                         f.si_unit[0] ? f.si_unit : "(dimensionless)", f.range,
                         f.si_unit[0] ? " " : "", f.si_unit);
        Py_XDECREF(t);
        Py_XDECREF(r);
        return -1;
    }
    kcs_vehicle_field_set(((kcs_py_design *)self)->vehicle, &f, x);
    return 0;
}

static PyMappingMethods design_mapping = {NULL, design_getitem, design_setitem};

static PyObject *design_field_info(PyObject *self, PyObject *key)
{
    (void)self;
    kcs_field_ref f;
    if (kcs_py_field(&f, key) < 0)
        return NULL;
    return Py_BuildValue("{s:s,s:s,s:s,s:d,s:s}", "path", f.path, "si_unit", f.si_unit,
                         "default_unit", f.default_unit, "default_scale", f.default_scale,
                         "range", f.range);
}

/* Every documented key that resolves to a numeric field. */
static PyObject *design_fields(PyObject *self, PyObject *unused)
{
    (void)self;
    (void)unused;
    PyObject *list = PyList_New(0);
    size_t n = kcs_design_field_count();
    for (size_t i = 0; list && i < n; i++) {
        kcs_field_info info;
        kcs_field_ref f;
        if (kcs_design_field(&info, i) != KCS_OK || kcs_vehicle_field_lookup(&f, info.path, NULL) != KCS_OK)
            continue;
        PyObject *s = PyUnicode_FromString(info.path);
        if (!s || PyList_Append(list, s) < 0)
            Py_CLEAR(list);
        Py_XDECREF(s);
    }
    return list;
}

static PyObject *design_warnings(PyObject *self, PyObject *unused)
{
    (void)unused;
    kcs_diag_list diags;
    kcs_diag_init(&diags);
    kcs_design_warnings(&diags, ((kcs_py_design *)self)->design);
    PyObject *list = PyList_New(0);
    for (size_t i = 0; list && i < diags.count; i++) {
        char buf[1024];
        kcs_warning_format(&diags.items[i], buf, sizeof buf);
        PyObject *s = PyUnicode_FromString(buf);
        if (!s || PyList_Append(list, s) < 0)
            Py_CLEAR(list);
        Py_XDECREF(s);
    }
    kcs_diag_dispose(&diags);
    return list;
}

static PyObject *design_reset(PyObject *self, PyObject *unused)
{
    (void)unused;
    kcs_py_design *o = (kcs_py_design *)self;
    *o->vehicle = *kcs_design_vehicle(o->design);
    Py_RETURN_NONE;
}

static PyObject *design_name(PyObject *self, void *c)
{
    (void)c;
    return PyUnicode_FromString(kcs_design_name(((kcs_py_design *)self)->design));
}

static PyObject *design_path(PyObject *self, void *c)
{
    (void)c;
    return PyUnicode_FromString(kcs_design_path(((kcs_py_design *)self)->design));
}

#define KW (PyCFunction)(void (*)(void))
static PyMethodDef design_methods[] = {
    {"field_info", design_field_info, METH_O, "field_info(path) -> dict: SI unit, design-file unit, range"},
    {"fields", design_fields, METH_NOARGS, "fields() -> [path]: every numeric design field"},
    {"warnings", design_warnings, METH_NOARGS, "warnings() -> [str]: values outside the plausible ranges"},
    {"reset", design_reset, METH_NOARGS, "reset(): undo every d[path] = x"},
    {"_budget", KW kcs_py_budget, METH_VARARGS | METH_KEYWORDS, NULL},
    {"_metric", KW kcs_py_metric, METH_VARARGS | METH_KEYWORDS, NULL},
    {"_dynamics", KW kcs_py_dynamics, METH_VARARGS | METH_KEYWORDS, NULL},
    {"_steering", KW kcs_py_steering, METH_VARARGS | METH_KEYWORDS, NULL},
    {"_sweep", KW kcs_py_sweep, METH_VARARGS | METH_KEYWORDS, NULL},
    {"_evaluate", KW kcs_py_evaluate, METH_VARARGS | METH_KEYWORDS, NULL},
    {NULL, NULL, 0, NULL},
};

static PyGetSetDef design_getset[] = {
    {"name", design_name, NULL, "the design's name: (or its file name)", NULL},
    {"path", design_path, NULL, "the file it was loaded from (or the name given to the text)", NULL},
    {NULL, NULL, NULL, NULL, NULL},
};

PyTypeObject kcs_py_design_type = {
    PyVarObject_HEAD_INIT(NULL, 0)
    .tp_name = "kcsteer._kcsteer.Design",
    .tp_basicsize = sizeof(kcs_py_design),
    .tp_dealloc = design_dealloc,
    .tp_as_mapping = &design_mapping,
    .tp_flags = Py_TPFLAGS_DEFAULT,
    .tp_doc = "A design; see kcsteer.Design.",
    .tp_methods = design_methods,
    .tp_getset = design_getset,
};
