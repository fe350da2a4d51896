/* Private: what the SVG writers of the output layer share. */
#ifndef JAW_OUTPUT_SVG_H
#define JAW_OUTPUT_SVG_H

#include <stdio.h>

/* Write text with XML's special characters escaped (NULL writes nothing). */
static inline void jaw_svg_put_text(FILE *f, const char *s) {
  for (; s && *s; ++s)
    switch (*s) {
    case '<': fputs("&lt;", f); break;
    case '>': fputs("&gt;", f); break;
    case '&': fputs("&amp;", f); break;
    case '"': fputs("&quot;", f); break;
    default: fputc(*s, f);
    }
}

#endif
