/* SPDX-License-Identifier: MIT */
/*
 * kcsteer._kcsteer: the CPython extension over the public C library (docs/python.md).
 * This file: the module, kcsteer.Error, the Ctrl-C window of long calls, loading designs.
 * No physics here: every number comes from the library.
 */
#define KCS_PY_MODULE_INIT
#include "kcsteer_priv.h"

#include <string.h>

PyObject *kcs_py_error;
PyThread_type_lock kcs_py_ipopt_lock;
volatile sig_atomic_t kcs_py_stop_flag;
static unsigned long main_thread; /* threading.main_thread().ident, read at import */

PyObject *kcs_py_raise_lines(int code, PyObject *lines)
{
    if (code == KCS_EINTR) {
        Py_DECREF(lines);
        PyErr_SetNone(PyExc_KeyboardInterrupt);
        return NULL;
    }
    if (code == KCS_ENOMEM) {
        Py_DECREF(lines);
        return PyErr_NoMemory();
    }
    PyObject *sep = PyUnicode_FromString("\n");
    PyObject *text = sep ? PyUnicode_Join(sep, lines) : NULL;
    Py_XDECREF(sep);
    PyObject *exc = text ? PyObject_CallOneArg(kcs_py_error, text) : NULL;
    Py_XDECREF(text);
    if (exc && PyObject_SetAttrString(exc, "diagnostics", lines) == 0) {
        PyObject *c = PyLong_FromLong(code);
        if (c && PyObject_SetAttrString(exc, "code", c) == 0)
            PyErr_SetObject(kcs_py_error, exc);
        Py_XDECREF(c);
    }
    Py_XDECREF(exc);
    Py_DECREF(lines);
    return NULL;
}

static int append_error(PyObject *lines, const kcs_error *e)
{
    char buf[1024];
    /* Without a file it is an error of the call: the message alone, as ValueError's are. */
    if (e->where.file)
        kcs_error_format(e, buf, sizeof buf);
    else
        snprintf(buf, sizeof buf, "%s", e->message);
    /* A note is a second line of the same finding: one list entry per line. */
    char *save = NULL;
    for (char *ln = strtok_r(buf, "\n", &save); ln; ln = strtok_r(NULL, "\n", &save)) {
        PyObject *s = PyUnicode_FromString(ln);
        if (!s || PyList_Append(lines, s) < 0) {
            Py_XDECREF(s);
            return -1;
        }
        Py_DECREF(s);
    }
    return 0;
}

PyObject *kcs_py_raise(const kcs_error *err, const kcs_design *d)
{
    kcs_error e = *err;
    if (d)
        kcs_design_locate_error(d, &e);
    PyObject *lines = PyList_New(0);
    if (!lines || append_error(lines, &e) < 0) {
        Py_XDECREF(lines);
        return NULL;
    }
    return kcs_py_raise_lines(e.code, lines);
}

PyObject *kcs_py_raise_diags(int code, const kcs_diag_list *diags)
{
    PyObject *lines = PyList_New(0);
    if (!lines)
        return NULL;
    for (size_t i = 0; i < diags->count; i++) {
        if (diags->items[i].code == KCS_EINTR)
            code = KCS_EINTR;
        if (append_error(lines, &diags->items[i]) < 0) {
            Py_DECREF(lines);
            return NULL;
        }
    }
    if (diags->dropped) {
        /* As the command line says it. */
        const char *file = diags->count ? diags->items[0].where.file : NULL;
        PyObject *s = file ? PyUnicode_FromFormat("%s: note: %zu more problems not shown", file, diags->dropped)
                           : PyUnicode_FromFormat("note: %zu more problems not shown", diags->dropped);
        if (!s || PyList_Append(lines, s) < 0) {
            Py_XDECREF(s);
            Py_DECREF(lines);
            return NULL;
        }
        Py_DECREF(s);
    }
    return kcs_py_raise_lines(code, lines);
}

static void on_sigint(int sig)
{
    (void)sig;
    kcs_py_stop_flag = 1;
}

void kcs_py_stop_begin(kcs_py_stop *s)
{
    s->active = 0;
    /* Signal handlers belong to the main thread: a call in another thread stops only when
     * a main-thread window catches Ctrl-C meanwhile (the flag is process-wide). */
    if (PyThread_get_thread_ident() != main_thread)
        return;
    kcs_py_stop_flag = 0;
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_sigint;
    sigemptyset(&sa.sa_mask);
    s->active = sigaction(SIGINT, &sa, &s->old) == 0;
}

int kcs_py_stop_end(kcs_py_stop *s)
{
    if (!s->active) {
        if (!kcs_py_stop_flag)
            return 0;
        PyErr_SetNone(PyExc_KeyboardInterrupt); /* the main thread's window clears the flag */
        return 1;
    }
    sigaction(SIGINT, &s->old, NULL);
    s->active = 0;
    if (!kcs_py_stop_flag)
        return 0;
    kcs_py_stop_flag = 0;
    /* Python's own handler decides: KeyboardInterrupt by default. */
    PyErr_SetInterrupt();
    if (PyErr_CheckSignals() == 0 && !PyErr_Occurred())
        PyErr_SetNone(PyExc_KeyboardInterrupt);
    return 1;
}

PyObject *kcs_py_vector(npy_intp n, double **data)
{
    PyObject *a = PyArray_SimpleNew(1, &n, NPY_DOUBLE);
    if (a)
        *data = (double *)PyArray_DATA((PyArrayObject *)a);
    return a;
}

int kcs_py_put_columns(PyObject *dict, const void *records, size_t stride, size_t n,
                       const kcs_py_column *cols, size_t ncols)
{
    for (size_t c = 0; c < ncols; c++) {
        double *a;
        PyObject *arr = kcs_py_vector((npy_intp)n, &a);
        if (!arr)
            return -1;
        for (size_t i = 0; i < n; i++)
            memcpy(&a[i], (const char *)records + i * stride + cols[c].offset, sizeof(double));
        if (kcs_py_set(dict, cols[c].name, arr) < 0)
            return -1;
    }
    return 0;
}

PyObject *kcs_py_matrix(npy_intp rows, npy_intp cols, double **data)
{
    npy_intp dims[2] = {rows, cols};
    PyObject *a = PyArray_SimpleNew(2, dims, NPY_DOUBLE);
    if (a)
        *data = (double *)PyArray_DATA((PyArrayObject *)a);
    return a;
}

int kcs_py_set(PyObject *dict, const char *key, PyObject *obj)
{
    if (!obj)
        return -1;
    int rc = PyDict_SetItemString(dict, key, obj);
    Py_DECREF(obj);
    return rc;
}

int kcs_py_set_num(PyObject *dict, const char *key, double v)
{
    return kcs_py_set(dict, key, PyFloat_FromDouble(v));
}

int kcs_py_field(kcs_field_ref *out, PyObject *path)
{
    const char *p = PyUnicode_Check(path) ? PyUnicode_AsUTF8(path) : NULL;
    if (!p) {
        if (!PyErr_Occurred())
            PyErr_SetString(PyExc_TypeError, "a design field path is a str such as 'front.roll_steer'");
        return -1;
    }
    kcs_error e = {0};
    if (kcs_vehicle_field_lookup(out, p, &e) != KCS_OK) {
        PyErr_SetString(PyExc_KeyError, e.message);
        return -1;
    }
    return 0;
}

int kcs_py_speed(double *out, PyObject *obj, const char *what)
{
    if (PyUnicode_Check(obj)) {
        const char *t = PyUnicode_AsUTF8(obj);
        kcs_error e = {0};
        if (!t)
            return -1;
        if (kcs_quantity_parse_as(out, t, "m/s", NULL, &e) != KCS_OK) {
            PyErr_Format(kcs_py_error, "%s: %s", what, e.message);
            return -1;
        }
    } else {
        *out = PyFloat_AsDouble(obj);
        if (*out == -1.0 && PyErr_Occurred())
            return -1;
    }
    if (!(*out >= 0.0) || *out > 1e12) {
        PyErr_Format(kcs_py_error, "%s must be a speed >= 0 m/s", what);
        return -1;
    }
    return 0;
}

/* ---- loading ------------------------------------------------------------------------------- */

static PyObject *design_new(kcs_design *d, char *name)
{
    kcs_py_design *o = PyObject_New(kcs_py_design, &kcs_py_design_type);
    if (!o) {
        kcs_design_free(d);
        free(name);
        return NULL;
    }
    o->design = d;
    o->name = name;
    o->vehicle = malloc(sizeof *o->vehicle);
    if (!o->vehicle) {
        Py_DECREF(o);
        return PyErr_NoMemory();
    }
    *o->vehicle = *kcs_design_vehicle(d);
    return (PyObject *)o;
}

/* The checks `kcsteer check` makes: the loader's findings, then the model's own check. */
static PyObject *load_common(int rc, kcs_design *d, char *name, kcs_diag_list *diags)
{
    if (rc == KCS_OK) {
        rc = kcs_design_check_analysable(d, diags);
    }
    if (rc != KCS_OK) {
        PyObject *r = kcs_py_raise_diags(rc, diags);
        kcs_design_free(d);
        free(name);
        return r;
    }
    return design_new(d, name);
}

static PyObject *py_load_file(PyObject *self, PyObject *arg)
{
    (void)self;
    PyObject *bytes = NULL;
    if (!PyUnicode_FSConverter(arg, &bytes))
        return NULL;
    kcs_diag_list diags;
    kcs_diag_init(&diags);
    kcs_design *d = NULL;
    int rc;
    Py_BEGIN_ALLOW_THREADS
    rc = kcs_design_load_file(&d, PyBytes_AS_STRING(bytes), &diags);
    Py_END_ALLOW_THREADS
    PyObject *r = load_common(rc, d, NULL, &diags);
    kcs_diag_dispose(&diags);
    Py_DECREF(bytes);
    return r;
}

static PyObject *py_parse(PyObject *self, PyObject *args)
{
    (void)self;
    const char *text, *name;
    Py_ssize_t len;
    if (!PyArg_ParseTuple(args, "s#s", &text, &len, &name))
        return NULL;
    char *own = strdup(name);
    if (!own)
        return PyErr_NoMemory();
    kcs_diag_list diags;
    kcs_diag_init(&diags);
    kcs_design *d = NULL;
    int rc = kcs_design_parse(&d, text, (size_t)len, own, &diags);
    PyObject *r = load_common(rc, d, own, &diags);
    kcs_diag_dispose(&diags);
    return r;
}

static PyObject *py_metrics(PyObject *self, PyObject *unused)
{
    (void)self;
    (void)unused;
    size_t n = kcs_metric_count();
    PyObject *list = PyList_New(0);
    for (size_t i = 0; list && i < n; i++) {
        const kcs_metric *m = kcs_metric_at(i);
        PyObject *t = Py_BuildValue("(sss)", m->name, m->unit, m->description);
        if (!t || PyList_Append(list, t) < 0) {
            Py_XDECREF(t);
            Py_CLEAR(list);
            break;
        }
        Py_DECREF(t);
    }
    return list;
}

static PyMethodDef module_methods[] = {
    {"load_file", py_load_file, METH_O, "load_file(path) -> Design: a design file, checked as `kcsteer check` does"},
    {"parse", py_parse, METH_VARARGS, "parse(text, name) -> Design: design YAML text; name is used in diagnostics"},
    {"metrics", py_metrics, METH_NOARGS, "metrics() -> [(name, unit, description)] of every metric"},
    {"optimise", (PyCFunction)(void (*)(void))kcs_py_optimise, METH_VARARGS | METH_KEYWORDS,
     "optimise(spec_path, starts=1, max_iter=100) -> dict"},
    {"explore", (PyCFunction)(void (*)(void))kcs_py_explore, METH_VARARGS | METH_KEYWORDS,
     "explore(spec_path, method, samples, seed=1, dist='normal') -> dict of arrays"},
    {"input_copies", kcs_py_input_copies, METH_NOARGS,
     "input_copies() -> int: inputs evaluate() had to copy (not contiguous float64) so far"},
    {NULL, NULL, 0, NULL},
};

static struct PyModuleDef module_def = {
    PyModuleDef_HEAD_INIT, "kcsteer._kcsteer",
    "The kcsteer C library (suspension K&C and steering design) from Python; see the kcsteer package.",
    -1, module_methods, NULL, NULL, NULL, NULL,
};

PyMODINIT_FUNC PyInit__kcsteer(void);
PyMODINIT_FUNC PyInit__kcsteer(void)
{
    import_array();
    if (PyType_Ready(&kcs_py_design_type) < 0)
        return NULL;
    PyObject *m = PyModule_Create(&module_def);
    if (!m)
        return NULL;
    kcs_py_error = PyErr_NewExceptionWithDoc("kcsteer.Error",
        "A design, spec or argument kcsteer refuses; .diagnostics lists the lines "
        "(FILE:LINE:COLUMN: error: ...), .code is the library's status.",
        PyExc_ValueError, NULL);
    Py_INCREF(&kcs_py_design_type);
    if (!kcs_py_error || PyModule_AddObject(m, "Error", kcs_py_error) < 0 ||
        PyModule_AddObject(m, "Design", (PyObject *)&kcs_py_design_type) < 0 ||
        PyModule_AddStringConstant(m, "version", KCS_VERSION_STRING) < 0 ||
        PyModule_AddObject(m, "G_MPS2", PyFloat_FromDouble(KCS_G_MPS2)) < 0 ||
        PyModule_AddObject(m, "DEG_PER_RAD", PyFloat_FromDouble(KCS_DEG_PER_RAD)) < 0) {
        Py_DECREF(m);
        return NULL;
    }
    Py_INCREF(kcs_py_error); /* the module's reference was stolen; keep ours */
    /* GSL must report, not abort the interpreter; the stop flag is what long loops poll. */
    PyObject *threading = PyImport_ImportModule("threading");
    PyObject *mt = threading ? PyObject_CallMethod(threading, "main_thread", NULL) : NULL;
    PyObject *ident = mt ? PyObject_GetAttrString(mt, "ident") : NULL;
    main_thread = ident ? PyLong_AsUnsignedLong(ident) : 0;
    Py_XDECREF(ident);
    Py_XDECREF(mt);
    Py_XDECREF(threading);
    if (PyErr_Occurred()) {
        Py_DECREF(m);
        return NULL;
    }
    kcs_py_ipopt_lock = PyThread_allocate_lock();
    if (!kcs_py_ipopt_lock) {
        Py_DECREF(m);
        return PyErr_NoMemory();
    }
    kcs_gsl_handler_install();
    kcs_stop_flag_set(&kcs_py_stop_flag);
    return m;
}
