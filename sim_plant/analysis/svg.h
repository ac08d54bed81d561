/* SPDX-License-Identifier: Apache-2.0 */
/* Minimal SVG line plots: panels with axes, ticks, labels, bands, lines and
 * a legend. Enough for profile plots and SIL reports; no dependencies.
 * Writes go to the caller's stream unchecked: the caller checks the stream
 * where it closes it (output_close, firmware/host/output.h), which sees any failed write. */
#ifndef TOOLS_SVG_H
#define TOOLS_SVG_H

#include <stdbool.h>
#include <stdio.h>

typedef struct {
    FILE *f;
    double x0, x1, y0, y1; /* data range */
    double px, py, pw, ph; /* plot area in pixels */
    int legend_items;
} svg_panel;

void svg_begin(FILE *f, int width, int height, const char *title);
void svg_end(FILE *f);

/* A panel whose outer box is (left, top, width, height) pixels. */
void svg_panel_begin(svg_panel *p, FILE *f, double left, double top, double width, double height,
                     double x0, double x1, double y0, double y1, const char *xlabel,
                     const char *ylabel);
void svg_band(svg_panel *p, const double *x, const double *lo, const double *hi, int n,
              const char *color, double opacity);
void svg_line(svg_panel *p, const double *x, const double *y, int n, const char *color,
              double width, const char *dash);
void svg_legend(svg_panel *p, const char *label, const char *color, bool band);

/* A vertical line at data x, or a horizontal one at data y, across the
 * plot area (dash NULL: solid). A value outside the range draws nothing. */
void svg_vline(svg_panel *p, double x, const char *color, const char *dash);
void svg_hline(svg_panel *p, double y, const char *color, const char *dash);

/* s as XML (and HTML) text: <, >, & and " escaped, a byte XML does not
 * accept (a control byte, invalid UTF-8) written as U+FFFD. */
void svg_escaped(FILE *f, const char *s);

/* Text at pixel (x, y); anchor "start", "middle" or "end"; escaped. */
void svg_text(FILE *f, double x, double y, const char *anchor, const char *color, const char *text);

/* Round range outwards to "nice" numbers. */
void svg_nice_range(double *lo, double *hi);

/* Palette entry i (cycles). */
const char *svg_color(int i);

#endif
