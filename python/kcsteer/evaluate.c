/* SPDX-License-Identifier: MIT */
/*
 * kcsteer._kcsteer: Design.evaluate — many designs at once through the batch API
 * (include/kcsteer/batch.h), or through kcs_metric_eval() one design at a time where the
 * batch plan refuses (a metric or field it does not cover, ay > 0). Inputs that are already
 * contiguous float64 vectors are read in place; the outputs are written straight into the
 * returned arrays. The GIL is released around each chunk; Ctrl-C stops the batch path
 * between chunks and the scalar path between designs.
 */
#include "kcsteer_priv.h"

#include <math.h>
#include <string.h>

static Py_ssize_t input_copies; /* inputs converted (not contiguous float64 vectors) so far */

PyObject *kcs_py_input_copies(PyObject *self, PyObject *unused)
{
    (void)self;
    (void)unused;
    return PyLong_FromSsize_t(input_copies);
}

typedef struct eval_job {
    size_t nf, nm, n;
    kcs_field_ref fref[KCS_SPEC_MAX_FREE];
    const char *fname[KCS_SPEC_MAX_FREE];
    const kcs_metric *metric[64];
    const char *metric_name[64];
    PyArrayObject *in_arr[KCS_SPEC_MAX_FREE];
    const double *in[KCS_SPEC_MAX_FREE];
    double *out[64];
    int *status;
    kcs_metric_args margs;
} eval_job;

/* The fields' and metrics' names, resolved: KeyError with the library's suggestion. */
static int resolve(eval_job *j, PyObject *fields, PyObject *metrics)
{
    j->nf = (size_t)PyTuple_GET_SIZE(fields);
    j->nm = (size_t)PyTuple_GET_SIZE(metrics);
    if (j->nf > KCS_SPEC_MAX_FREE || j->nm > 64 || j->nm == 0) {
        PyErr_Format(kcs_py_error, "evaluate takes 1 to 64 metrics and at most %d fields",
                     KCS_SPEC_MAX_FREE);
        return -1;
    }
    for (size_t i = 0; i < j->nf; i++) {
        if (kcs_py_field(&j->fref[i], PyTuple_GET_ITEM(fields, i)) < 0)
            return -1;
        j->fname[i] = PyUnicode_AsUTF8(PyTuple_GET_ITEM(fields, i));
        for (size_t k = 0; k < i; k++)
            if (j->fref[k].offset == j->fref[i].offset) {
                PyErr_Format(kcs_py_error, "field '%s' is given twice", j->fname[i]);
                return -1;
            }
    }
    for (size_t i = 0; i < j->nm; i++) {
        const char *name = PyUnicode_AsUTF8(PyTuple_GET_ITEM(metrics, i));
        kcs_error e = {0};
        if (!name)
            return -1;
        j->metric_name[i] = name;
        if (kcs_metric_lookup(&j->metric[i], name, &e) != KCS_OK) {
            PyErr_SetString(PyExc_KeyError, e.message);
            return -1;
        }
    }
    return 0;
}

/* Each input as a contiguous float64 vector (in place when it is one already); scalars and
 * 0-d arrays are repeated to the common length. */
static int inputs(eval_job *j, PyObject *arrays)
{
    Py_ssize_t n = -1;
    for (size_t i = 0; i < j->nf; i++) {
        PyObject *obj = PyTuple_GET_ITEM(arrays, i);
        PyObject *a = PyArray_FROMANY(obj, NPY_DOUBLE, 0, 1, NPY_ARRAY_IN_ARRAY);
        if (!a)
            return -1;
        if (a != obj)
            input_copies++;
        j->in_arr[i] = (PyArrayObject *)a;
        if (PyArray_NDIM(j->in_arr[i]) == 1) {
            Py_ssize_t len = PyArray_DIM(j->in_arr[i], 0);
            if (n >= 0 && len != n) {
                PyErr_Format(kcs_py_error, "'%s' has %zd values, the fields before it %zd", j->fname[i],
                             len, n);
                return -1;
            }
            n = len;
        }
    }
    j->n = n < 0 ? 1 : (size_t)n;
    for (size_t i = 0; i < j->nf; i++) {
        if (PyArray_NDIM(j->in_arr[i]) == 0) {
            double x = *(const double *)PyArray_DATA(j->in_arr[i]);
            double *d;
            PyObject *full = kcs_py_vector((npy_intp)j->n, &d);
            if (!full)
                return -1;
            for (size_t k = 0; k < j->n; k++)
                d[k] = x;
            Py_SETREF(j->in_arr[i], (PyArrayObject *)full);
        }
        j->in[i] = (const double *)PyArray_DATA(j->in_arr[i]);
    }
    return 0;
}

/* Designs [first, first + count) through kcs_metric_eval(); a design one metric refuses
 * gets that status and NaN everywhere, as the batch path gives it. */
static void scalar_chunk(const eval_job *j, kcs_vehicle *work, size_t first, size_t count)
{
    for (size_t i = first; i < first + count && !kcs_stop_requested(); i++) {
        for (size_t f = 0; f < j->nf; f++)
            kcs_vehicle_field_set(work, &j->fref[f], j->in[f][i]);
        j->status[i] = KCS_OK;
        for (size_t m = 0; m < j->nm; m++) {
            int rc = kcs_metric_eval(&j->out[m][i], j->metric[m], work, &j->margs, NULL);
            if (rc != KCS_OK) {
                j->status[i] = rc;
                for (size_t k = 0; k < j->nm; k++)
                    j->out[k][i] = (double)NAN;
                break;
            }
        }
    }
}

static int batch_chunk(const eval_job *j, const kcs_batch *b, size_t first, size_t count, kcs_error *e)
{
    const double *in[KCS_SPEC_MAX_FREE];
    double *out[64];
    for (size_t f = 0; f < j->nf; f++)
        in[f] = j->in[f] + first;
    for (size_t m = 0; m < j->nm; m++)
        out[m] = j->out[m] + first;
    return kcs_batch_eval(out, j->status + first, b, in, count, e);
}

/* The loop over chunks; -1 with an exception set on Ctrl-C or a failure. */
static int run(eval_job *j, const kcs_batch *b, const kcs_vehicle *base, size_t chunk)
{
    kcs_vehicle *work = NULL;
    if (!b) {
        work = malloc(sizeof *work);
        if (!work) {
            PyErr_NoMemory();
            return -1;
        }
        *work = *base;
    }
    int rc = KCS_OK;
    kcs_error e = {0};
    /* Ctrl-C sets the library's flag: the scalar path sees it at the next design (and an
     * on-centre metric inside its ODE), the batch path at the next chunk. */
    kcs_py_stop stop;
    kcs_py_stop_begin(&stop);
    for (size_t first = 0; first < j->n && rc == KCS_OK && !kcs_stop_requested(); first += chunk) {
        size_t count = j->n - first < chunk ? j->n - first : chunk;
        Py_BEGIN_ALLOW_THREADS
        if (b)
            rc = batch_chunk(j, b, first, count, &e);
        else
            scalar_chunk(j, work, first, count);
        Py_END_ALLOW_THREADS
        if (!stop.active && PyErr_CheckSignals() < 0) { /* outside the main thread */
            free(work);
            return -1;
        }
    }
    free(work);
    if (kcs_py_stop_end(&stop))
        return -1;
    if (rc != KCS_OK) {
        kcs_py_raise(&e, NULL);
        return -1;
    }
    return 0;
}

/* True when [a, a + an) and [b, b + bn) share a byte. */
static int overlap(const void *a, size_t an, const void *b, size_t bn)
{
    const char *p = a, *q = b;
    return p < q + bn && q < p + an;
}

/* out[name] checked: a writeable C-contiguous float64 vector of n values that shares no
 * memory with an input or another output (the kernels read and write chunk by chunk). */
static int out_array(eval_job *j, size_t m, PyObject *name, PyObject *obj)
{
    const char *nm = PyUnicode_AsUTF8(name);
    if (!nm)
        return -1;
    if (!PyArray_Check(obj)) {
        PyErr_Format(PyExc_TypeError, "out['%s'] must be a numpy array, not %.100s", nm, Py_TYPE(obj)->tp_name);
        return -1;
    }
    PyArrayObject *a = (PyArrayObject *)obj;
    if (PyArray_TYPE(a) != NPY_DOUBLE || !PyArray_ISNOTSWAPPED(a)) {
        PyErr_Format(PyExc_TypeError, "out['%s'] must have dtype float64 (native byte order), not %S", nm,
                     (PyObject *)PyArray_DESCR(a));
        return -1;
    }
    if (PyArray_NDIM(a) != 1 || PyArray_DIM(a, 0) != (npy_intp)j->n) {
        PyErr_Format(PyExc_ValueError, "out['%s'] must have shape (%zu,), one value per design", nm, j->n);
        return -1;
    }
    if (!PyArray_IS_C_CONTIGUOUS(a)) {
        PyErr_Format(PyExc_ValueError, "out['%s'] must be contiguous", nm);
        return -1;
    }
    if (!PyArray_ISWRITEABLE(a)) {
        PyErr_Format(PyExc_ValueError, "out['%s'] is read-only", nm);
        return -1;
    }
    double *d = (double *)PyArray_DATA(a);
    size_t bytes = j->n * sizeof(double);
    for (size_t f = 0; f < j->nf; f++)
        if (overlap(d, bytes, j->in[f], bytes)) {
            PyErr_Format(PyExc_ValueError, "out['%s'] shares memory with the input '%s'", nm, j->fname[f]);
            return -1;
        }
    for (size_t k = 0; k < m; k++)
        if (overlap(d, bytes, j->out[k], bytes)) {
            PyErr_Format(PyExc_ValueError, "out['%s'] shares memory with out['%s']", nm,
                         j->metric_name[k]);
            return -1;
        }
    j->out[m] = d;
    return 0;
}

/* The result dict: out's arrays (checked, written in place) or fresh ones. */
static PyObject *outputs(eval_job *j, PyObject *metrics, PyObject *out, PyObject **status)
{
    if (out && !PyDict_Check(out)) {
        PyErr_Format(PyExc_TypeError, "out must be a dict of numpy arrays, one per metric, not %.100s",
                     Py_TYPE(out)->tp_name);
        return NULL;
    }
    if (out) {
        PyObject *key, *val;
        Py_ssize_t pos = 0;
        while (PyDict_Next(out, &pos, &key, &val)) {
            int found = PySequence_Contains(metrics, key);
            if (found < 0)
                return NULL;
            if (!found) {
                PyErr_Format(PyExc_ValueError, "out has %R, which is not one of the metrics", key);
                return NULL;
            }
        }
    }
    PyObject *d = PyDict_New();
    npy_intp n = (npy_intp)j->n;
    *status = PyArray_SimpleNew(1, &n, NPY_INT);
    if (!d || !*status) {
        Py_XDECREF(d);
        return NULL;
    }
    j->status = (int *)PyArray_DATA((PyArrayObject *)*status);
    /* Without out=, one (metrics, designs) block whose rows are the results: one large
     * mapping (numpy asks for huge pages) costs the same page faults on every call, where
     * one array per metric was fast or several times slower by the heap's state. */
    PyObject *block = NULL;
    if (!out) {
        npy_intp dims[2] = {(npy_intp)j->nm, n};
        block = PyArray_SimpleNew(2, dims, NPY_DOUBLE);
        if (!block) {
            Py_DECREF(d);
            return NULL;
        }
    }
    for (size_t m = 0; m < j->nm; m++) {
        PyObject *name = PyTuple_GET_ITEM(metrics, m), *a;
        if (out) {
            a = PyDict_GetItemWithError(out, name);
            if (!a) {
                if (!PyErr_Occurred())
                    PyErr_Format(PyExc_ValueError, "out has no array for the metric '%s'", j->metric_name[m]);
                Py_DECREF(d);
                return NULL;
            }
            if (out_array(j, m, name, a) < 0) {
                Py_DECREF(d);
                return NULL;
            }
            Py_INCREF(a);
        } else {
            a = PySequence_GetItem(block, (Py_ssize_t)m); /* a view of row m */
            if (a)
                j->out[m] = (double *)PyArray_DATA((PyArrayObject *)a);
        }
        if (!a || PyDict_SetItem(d, name, a) < 0) {
            Py_XDECREF(a);
            Py_XDECREF(block);
            Py_DECREF(d);
            return NULL;
        }
        Py_DECREF(a);
    }
    Py_XDECREF(block);
    return d;
}

PyObject *kcs_py_evaluate(PyObject *self, PyObject *args, PyObject *kw)
{
    static char *kwl[] = {"fields", "arrays", "metrics", "ay_mps2", "ax_mps2", "speed", "chunk", "path", "out", NULL};
    PyObject *fields, *arrays, *metrics, *speed_obj = NULL, *out_obj = NULL;
    Py_ssize_t chunk = 65536;
    const char *path = "auto";
    eval_job *j = calloc(1, sizeof *j);
    if (!j)
        return PyErr_NoMemory();
    PyObject *res = NULL, *dict = NULL, *status = NULL;
    kcs_batch *b = NULL;
    if (!PyArg_ParseTupleAndKeywords(args, kw, "O!O!O!|ddOnsO", kwl, &PyTuple_Type, &fields, &PyTuple_Type,
                                     &arrays, &PyTuple_Type, &metrics, &j->margs.ay_mps2, &j->margs.ax_mps2,
                                     &speed_obj, &chunk, &path, &out_obj))
        goto out;
    if (speed_obj && speed_obj != Py_None && kcs_py_speed(&j->margs.speed_mps, speed_obj, "speed") < 0)
        goto out;
    int want_batch = strcmp(path, "batch") == 0, want_scalar = strcmp(path, "scalar") == 0;
    if ((!want_batch && !want_scalar && strcmp(path, "auto") != 0) || chunk < 1 ||
        PyTuple_GET_SIZE(arrays) != PyTuple_GET_SIZE(fields)) {
        PyErr_SetString(kcs_py_error, "path is auto, batch or scalar, chunk >= 1, one array per field");
        goto out;
    }
    if (resolve(j, fields, metrics) < 0 || inputs(j, arrays) < 0)
        goto out;
    const kcs_vehicle *base = ((kcs_py_design *)self)->vehicle;
    if (!want_scalar) {
        kcs_error e = {0};
        if (kcs_batch_create(&b, base, j->fname, j->nf, j->metric, j->nm, &j->margs, &e) != KCS_OK) {
            if (want_batch || e.code != KCS_EINVAL) {
                kcs_py_raise(&e, NULL); /* about the call, not a place in the design */
                goto out;
            }
            b = NULL; /* not covered by the batch path: the scalar path gives the same values */
        }
    }
    dict = outputs(j, metrics, out_obj == Py_None ? NULL : out_obj, &status);
    if (!dict || run(j, b, base, (size_t)chunk) < 0)
        goto out;
    res = Py_BuildValue("(OOs)", dict, status, b ? "batch" : "scalar");
out:
    kcs_batch_free(b);
    for (size_t i = 0; i < KCS_SPEC_MAX_FREE; i++)
        Py_XDECREF(j->in_arr[i]);
    Py_XDECREF(dict);
    Py_XDECREF(status);
    free(j);
    return res;
}
