/* The gnuplot preamble both figure writers share: one copy of a script's
 * plotting commands draws PNG and SVG, `reset` keeping the two passes alike
 * (it leaves terminal, output, encoding and linetypes). A printf format
 * whose one %s is the figure's file name without extension; close the loop
 * with "}". */
#ifndef ROLLCD_IO_GNUPLOT_OUTPUTS_H
#define ROLLCD_IO_GNUPLOT_OUTPUTS_H

#define RCD_GNUPLOT_BOTH_FORMATS                                                                 \
    "do for [format in 'png svg'] {\n"                                                           \
    "if (format eq 'png') {\n"                                                                   \
    "    set terminal pngcairo size width,height enhanced font font_spec\n"                     \
    "} else {\n"                                                                                 \
    "    set terminal svg size width,height dynamic enhanced font font_spec background rgb 'white'\n" \
    "}\n"                                                                                        \
    "set output '%s.'.format\n"                                                                  \
    "reset\n"

#endif
