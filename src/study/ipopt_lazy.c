/* SPDX-License-Identifier: MIT */
/*
 * kcsteer: Ipopt loaded when the first problem is created, not when kcsteer starts.
 *
 * libkcsteer is not linked against libipopt: these definitions of the Ipopt C functions
 * optim_ipopt.c calls load it with dlopen() on first use and forward to it. A command that
 * never optimises (explore, budget, sweep, ...) then does not load Ipopt and what it
 * needs (MUMPS, BLAS and LAPACK, the Fortran and C++ runtimes): about 6 ms of every start
 * on the project's machine, the larger part of kcsteer's start-up. The declarations come
 * from Ipopt's own header, so a signature that does not match fails to compile.
 *
 * KCS_IPOPT_SONAME is the library's soname, read from it at configure time (src/meson.build).
 * Ipopt is not thread-safe (its MUMPS), so neither is the first call here.
 */
#include <dlfcn.h>
#include <stdio.h>

#include <IpStdCInterface.h>

#ifndef KCS_IPOPT_SONAME
#define KCS_IPOPT_SONAME "libipopt.so.1"
#endif

/* The Ipopt functions kcsteer calls, resolved from the library once. */
static struct ipopt_api {
    int tried, ok;
    IpoptProblem (*create)(Index, Number *, Number *, Index, Number *, Number *, Index, Index, Index,
                           Eval_F_CB, Eval_G_CB, Eval_Grad_F_CB, Eval_Jac_G_CB, Eval_H_CB);
    void (*free_problem)(IpoptProblem);
    Bool (*str_option)(IpoptProblem, char *, char *);
    Bool (*num_option)(IpoptProblem, char *, Number);
    Bool (*int_option)(IpoptProblem, char *, Int);
    Bool (*output_file)(IpoptProblem, char *, Int);
    Bool (*intermediate)(IpoptProblem, Intermediate_CB);
    enum ApplicationReturnStatus (*solve)(IpoptProblem, Number *, Number *, Number *, Number *, Number *,
                                          Number *, UserDataPtr);
} api;

/* dlsym()'s object pointer as a function pointer: POSIX guarantees the conversion. */
#define RESOLVE(field, name) (*(void **)&api.field = dlsym(h, name)) != NULL

/* Loads Ipopt the first time; 1 when every function was found. A failure (an installation
 * without the library kcsteer was built against) is said once on stderr: the caller then
 * sees CreateIpoptProblem fail. */
static int ipopt_loaded(void)
{
    if (api.tried)
        return api.ok;
    api.tried = 1;
    void *h = dlopen(KCS_IPOPT_SONAME, RTLD_LAZY | RTLD_LOCAL);
    if (!h) {
        fprintf(stderr, "kcsteer: cannot load Ipopt: %s\n", dlerror());
        return 0;
    }
    api.ok = RESOLVE(create, "CreateIpoptProblem") && RESOLVE(free_problem, "FreeIpoptProblem") &&
             RESOLVE(str_option, "AddIpoptStrOption") && RESOLVE(num_option, "AddIpoptNumOption") &&
             RESOLVE(int_option, "AddIpoptIntOption") && RESOLVE(output_file, "OpenIpoptOutputFile") &&
             RESOLVE(intermediate, "SetIntermediateCallback") && RESOLVE(solve, "IpoptSolve");
    if (!api.ok)
        fprintf(stderr, "kcsteer: cannot load Ipopt: %s lacks a function kcsteer calls\n", KCS_IPOPT_SONAME);
    return api.ok;
}

IpoptProblem CreateIpoptProblem(Index n, Number *x_L, Number *x_U, Index m, Number *g_L, Number *g_U,
                                Index nele_jac, Index nele_hess, Index index_style, Eval_F_CB eval_f,
                                Eval_G_CB eval_g, Eval_Grad_F_CB eval_grad_f, Eval_Jac_G_CB eval_jac_g,
                                Eval_H_CB eval_h)
{
    if (!ipopt_loaded())
        return NULL;
    return api.create(n, x_L, x_U, m, g_L, g_U, nele_jac, nele_hess, index_style, eval_f, eval_g, eval_grad_f,
                      eval_jac_g, eval_h);
}

/* The functions below take a problem, so CreateIpoptProblem() has loaded Ipopt already. */

void FreeIpoptProblem(IpoptProblem p)
{
    if (api.ok)
        api.free_problem(p);
}

Bool AddIpoptStrOption(IpoptProblem p, char *keyword, char *val)
{
    return api.ok ? api.str_option(p, keyword, val) : FALSE;
}

Bool AddIpoptNumOption(IpoptProblem p, char *keyword, Number val)
{
    return api.ok ? api.num_option(p, keyword, val) : FALSE;
}

Bool AddIpoptIntOption(IpoptProblem p, char *keyword, Int val)
{
    return api.ok ? api.int_option(p, keyword, val) : FALSE;
}

Bool OpenIpoptOutputFile(IpoptProblem p, char *file_name, Int print_level)
{
    return api.ok ? api.output_file(p, file_name, print_level) : FALSE;
}

Bool SetIntermediateCallback(IpoptProblem p, Intermediate_CB cb)
{
    return api.ok ? api.intermediate(p, cb) : FALSE;
}

enum ApplicationReturnStatus IpoptSolve(IpoptProblem p, Number *x, Number *g, Number *obj_val, Number *mult_g,
                                        Number *mult_x_L, Number *mult_x_U, UserDataPtr user_data)
{
    return api.ok ? api.solve(p, x, g, obj_val, mult_g, mult_x_L, mult_x_U, user_data) : Internal_Error;
}
