/* SPDX-License-Identifier: MIT */
/*
 * kcsteer: PLplot loaded when the first plot is drawn, not when kcsteer starts.
 *
 * libkcsteer is not linked against libplplot: these definitions of the PLplot functions
 * plot.c calls load it with dlopen() on first use and forward to it, so a command that
 * draws nothing does not load PLplot and its eleven libraries (fonts, PNG, compression,
 * triangulation): about 3 ms of every start on the project's machine. The declarations
 * come from PLplot's own header (plinit is c_plinit there, and so on), so a signature that
 * does not match fails to compile.
 *
 * KCS_PLPLOT_SONAME is the library's soname, read from it at configure time
 * (src/meson.build). PLplot is loaded RTLD_GLOBAL: its drivers are modules it loads itself.
 */
#include <dlfcn.h>
#include <stdio.h>

#include <plplot/plplot.h>

#ifndef KCS_PLPLOT_SONAME
#define KCS_PLPLOT_SONAME "libplplot.so.17"
#endif

/* PLplot's function @p name, or NULL (said once on stderr: the plot is then not drawn). */
static void *plplot_fn(const char *name)
{
    static void *lib;
    static int failed;
    if (!lib && !failed && !(lib = dlopen(KCS_PLPLOT_SONAME, RTLD_LAZY | RTLD_GLOBAL))) {
        failed = 1;
        fprintf(stderr, "kcsteer: cannot load PLplot: %s\n", dlerror());
    }
    void *f = lib ? dlsym(lib, name) : NULL;
    if (lib && !f && !failed) {
        failed = 1;
        fprintf(stderr, "kcsteer: cannot load PLplot: %s lacks %s\n", KCS_PLPLOT_SONAME, name);
    }
    return f;
}

/* Defines PLplot's @p name (the header's c_ name) to forward @p args to the library's.
 * dlsym()'s object pointer is stored through a void ** (the conversion POSIX guarantees). */
#define FORWARD(name, params, args)                                                       \
    void name params                                                                    \
    {                                                                                   \
        static void(*fn) params;                                                        \
        if (!fn)                                                                        \
            *(void **)&fn = plplot_fn("c_" #name);                                      \
        if (fn)                                                                         \
            fn args;                                                                    \
    }

FORWARD(pladv, (PLINT page), (page))
FORWARD(plbox, (PLCHAR_VECTOR xopt, PLFLT xtick, PLINT nxsub, PLCHAR_VECTOR yopt, PLFLT ytick, PLINT nysub),
        (xopt, xtick, nxsub, yopt, ytick, nysub))
FORWARD(plcol0, (PLINT icol0), (icol0))
FORWARD(plend, (void), ())
FORWARD(plfill, (PLINT n, PLFLT_VECTOR x, PLFLT_VECTOR y), (n, x, y))
FORWARD(plgvpd, (PLFLT_NC_SCALAR xmin, PLFLT_NC_SCALAR xmax, PLFLT_NC_SCALAR ymin, PLFLT_NC_SCALAR ymax),
        (xmin, xmax, ymin, ymax))
FORWARD(plgvpw, (PLFLT_NC_SCALAR xmin, PLFLT_NC_SCALAR xmax, PLFLT_NC_SCALAR ymin, PLFLT_NC_SCALAR ymax),
        (xmin, xmax, ymin, ymax))
FORWARD(plinit, (void), ())
FORWARD(pljoin, (PLFLT x1, PLFLT y1, PLFLT x2, PLFLT y2), (x1, y1, x2, y2))
FORWARD(pllegend,
        (PLFLT_NC_SCALAR legend_width, PLFLT_NC_SCALAR legend_height, PLINT opt, PLINT position, PLFLT x,
         PLFLT y, PLFLT plot_width, PLINT bg_color, PLINT bb_color, PLINT bb_style, PLINT nrow, PLINT ncolumn,
         PLINT nlegend, PLINT_VECTOR opt_array, PLFLT text_offset, PLFLT text_scale, PLFLT text_spacing,
         PLFLT text_justification, PLINT_VECTOR text_colors, PLCHAR_MATRIX text, PLINT_VECTOR box_colors,
         PLINT_VECTOR box_patterns, PLFLT_VECTOR box_scales, PLFLT_VECTOR box_line_widths,
         PLINT_VECTOR line_colors, PLINT_VECTOR line_styles, PLFLT_VECTOR line_widths,
         PLINT_VECTOR symbol_colors, PLFLT_VECTOR symbol_scales, PLINT_VECTOR symbol_numbers,
         PLCHAR_MATRIX symbols),
        (legend_width, legend_height, opt, position, x, y, plot_width, bg_color, bb_color, bb_style, nrow,
         ncolumn, nlegend, opt_array, text_offset, text_scale, text_spacing, text_justification, text_colors,
         text, box_colors, box_patterns, box_scales, box_line_widths, line_colors, line_styles, line_widths,
         symbol_colors, symbol_scales, symbol_numbers, symbols))
FORWARD(plline, (PLINT n, PLFLT_VECTOR x, PLFLT_VECTOR y), (n, x, y))
FORWARD(pllsty, (PLINT lin), (lin))
FORWARD(plmtex, (PLCHAR_VECTOR side, PLFLT disp, PLFLT pos, PLFLT just, PLCHAR_VECTOR text),
        (side, disp, pos, just, text))
FORWARD(plpoin, (PLINT n, PLFLT_VECTOR x, PLFLT_VECTOR y, PLINT code), (n, x, y, code))
FORWARD(plptex, (PLFLT x, PLFLT y, PLFLT dx, PLFLT dy, PLFLT just, PLCHAR_VECTOR text),
        (x, y, dx, dy, just, text))
FORWARD(plschr, (PLFLT def, PLFLT scale), (def, scale))
FORWARD(plscmap0, (PLINT_VECTOR r, PLINT_VECTOR g, PLINT_VECTOR b, PLINT ncol0), (r, g, b, ncol0))
FORWARD(plscmap0n, (PLINT ncol0), (ncol0))
FORWARD(plsdev, (PLCHAR_VECTOR devname), (devname))
FORWARD(plsfnam, (PLCHAR_VECTOR fnam), (fnam))
FORWARD(plspage, (PLFLT xp, PLFLT yp, PLINT xleng, PLINT yleng, PLINT xoff, PLINT yoff),
        (xp, yp, xleng, yleng, xoff, yoff))
FORWARD(plssym, (PLFLT def, PLFLT scale), (def, scale))
FORWARD(plvpor, (PLFLT xmin, PLFLT xmax, PLFLT ymin, PLFLT ymax), (xmin, xmax, ymin, ymax))
FORWARD(plwidth, (PLFLT width), (width))
FORWARD(plwind, (PLFLT xmin, PLFLT xmax, PLFLT ymin, PLFLT ymax), (xmin, xmax, ymin, ymax))
