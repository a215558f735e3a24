/* SPDX-License-Identifier: MIT */
/* kcsteer._kcsteer: what the extension's source files share (docs/python.md). */
#ifndef KCSTEER_PY_PRIV_H
#define KCSTEER_PY_PRIV_H

#define PY_SSIZE_T_CLEAN
#include <Python.h>

/* One numpy C-API table for the whole extension, imported in _kcsteer.c. */
#define PY_ARRAY_UNIQUE_SYMBOL kcs_py_array_api
#ifndef KCS_PY_MODULE_INIT
#define NO_IMPORT_ARRAY
#endif
#include <numpy/arrayobject.h>

#include <kcsteer/kcsteer.h>

/** A loaded design: the file's findings map and a working model that d[path] = x writes. */
typedef struct kcs_py_design {
    PyObject_HEAD
    kcs_design *design;   ///< owns the locations the diagnostics point at
    kcs_vehicle *vehicle; ///< the working model (a copy of the design's, then edited)
    char *name;           ///< the name given to a parsed text (the design borrows it)
} kcs_py_design;

extern PyTypeObject kcs_py_design_type;
/** kcsteer.Error (a ValueError subclass), made in the module's init. */
extern PyObject *kcs_py_error;
/** Held around every Ipopt solve (Ipopt 3.11 is not thread-safe); made in the module's init. */
extern PyThread_type_lock kcs_py_ipopt_lock;

/** Raise kcsteer.Error with @p n diagnostics lines (the attribute `diagnostics`), or
 *  KeyboardInterrupt for KCS_EINTR and MemoryError for KCS_ENOMEM. Returns NULL. */
PyObject *kcs_py_raise_lines(int code, PyObject *lines);
/** The same for one kcs_error, located in @p d when it names design keys (d may be NULL). */
PyObject *kcs_py_raise(const kcs_error *err, const kcs_design *d);
/** The same for a diagnostics list. */
PyObject *kcs_py_raise_diags(int code, const kcs_diag_list *diags);

/** Ctrl-C during a long library call: SIGINT sets the library's stop flag instead of
 *  Python's, from kcs_py_stop_begin() to kcs_py_stop_end(); the latter hands a caught
 *  SIGINT back to Python (KeyboardInterrupt, or the handler the user installed). */
typedef struct kcs_py_stop {
    int active;
    struct sigaction old;
} kcs_py_stop;
void kcs_py_stop_begin(kcs_py_stop *s);
/** @return 1 when SIGINT arrived (a Python exception is then set), else 0. */
int kcs_py_stop_end(kcs_py_stop *s);
/** The flag the library polls (kcs_stop_flag_set); set by SIGINT in a stop window. */
extern volatile sig_atomic_t kcs_py_stop_flag;

/** A new 1-D float64 array of @p n values; @p data receives its buffer. */
PyObject *kcs_py_vector(npy_intp n, double **data);
/** A new 2-D float64 array of @p rows x @p cols. */
PyObject *kcs_py_matrix(npy_intp rows, npy_intp cols, double **data);
/** Set d[key] = PyFloat(v) (a new reference is stolen); -1 on failure. */
int kcs_py_set_num(PyObject *dict, const char *key, double v);
/** Set d[key] = obj, stealing obj; -1 on failure (obj NULL is a failure). */
int kcs_py_set(PyObject *dict, const char *key, PyObject *obj);

/** A column of a result table: a double member of a record struct. */
typedef struct kcs_py_column {
    const char *name;
    size_t offset; ///< of the double in the record
} kcs_py_column;
/** dict[name] = array of records[i].member, for each of @p cols; -1 on failure. */
int kcs_py_put_columns(PyObject *dict, const void *records, size_t stride, size_t n,
                       const kcs_py_column *cols, size_t ncols);

/** Resolve a design field path; KeyError with the library's did-you-mean text. */
int kcs_py_field(kcs_field_ref *out, PyObject *path);
/** A speed in m/s from a number (m/s) or text with a unit ("100 km/h"); -1 on failure. */
int kcs_py_speed(double *out, PyObject *obj, const char *what);

/* The methods of Design, by file. */
PyObject *kcs_py_budget(PyObject *self, PyObject *args, PyObject *kw);
PyObject *kcs_py_metric(PyObject *self, PyObject *args, PyObject *kw);
PyObject *kcs_py_dynamics(PyObject *self, PyObject *args, PyObject *kw);
PyObject *kcs_py_steering(PyObject *self, PyObject *args, PyObject *kw);
PyObject *kcs_py_sweep(PyObject *self, PyObject *args, PyObject *kw);
PyObject *kcs_py_evaluate(PyObject *self, PyObject *args, PyObject *kw);
/* Module functions. */
PyObject *kcs_py_optimise(PyObject *self, PyObject *args, PyObject *kw);
PyObject *kcs_py_explore(PyObject *self, PyObject *args, PyObject *kw);
PyObject *kcs_py_input_copies(PyObject *self, PyObject *unused);

#endif
