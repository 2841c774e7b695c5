#!/usr/bin/awk -f
# trace-plot.awk — draws a furview --trace CSV as an SVG: mean and max tip displacement (per hair
# length, left axis) and energy (right axis, scaled to its peak) over time, the angular velocity
# shaded behind. Usage: awk -f docs/trace-plot.awk trace.csv > trace.svg
BEGIN { FS = ","; W = 640; H = 300; L = 50; R = 60; T = 30; B = 40 }
NR == 1 { next }
{
    n++; t[n] = $1; w[n] = $3; md[n] = $4; mx[n] = $5; e[n] = $7
    if ($1 > tmax) tmax = $1
    if ($5 > dmax) dmax = $5
    if ($7 > emax) emax = $7
    if ($3 > wmax) wmax = $3
}
function X(v) { return L + (W - L - R) * v / tmax }
function Y(v, top) { return H - B - (H - T - B) * v / top }
function line(arr, top, colour, dash,   i, d) {
    d = ""
    for (i = 1; i <= n; i++) d = d sprintf("%s%.1f,%.1f ", i == 1 ? "M" : "L", X(t[i]), Y(arr[i], top))
    printf "<path d=\"%s\" fill=\"none\" stroke=\"%s\" stroke-width=\"1.6\"%s/>\n", d, colour, dash
}
END {
    dtop = dmax > 0 ? dmax * 1.1 : 1; etop = emax > 0 ? emax * 1.1 : 1; wtop = wmax > 0 ? wmax * 1.1 : 1
    printf "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"%d\" height=\"%d\" font-family=\"sans-serif\" font-size=\"11\">\n", W, H
    printf "<rect width=\"100%%\" height=\"100%%\" fill=\"white\"/>\n"
    d = sprintf("M%.1f,%.1f ", X(t[1]), Y(0, wtop))
    for (i = 1; i <= n; i++) d = d sprintf("L%.1f,%.1f ", X(t[i]), Y(w[i], wtop))
    d = d sprintf("L%.1f,%.1f Z", X(t[n]), Y(0, wtop))
    printf "<path d=\"%s\" fill=\"#eeeeee\"/>\n", d
    printf "<line x1=\"%d\" y1=\"%d\" x2=\"%d\" y2=\"%d\" stroke=\"black\"/>\n", L, H - B, W - R, H - B
    printf "<line x1=\"%d\" y1=\"%d\" x2=\"%d\" y2=\"%d\" stroke=\"black\"/>\n", L, T, L, H - B
    for (s = 0; s <= tmax + 1e-9; s += 1) {
        printf "<text x=\"%.1f\" y=\"%d\" text-anchor=\"middle\">%g s</text>\n", X(s), H - B + 15, s
    }
    for (k = 0; k <= 4; k++) {
        v = dtop * k / 4
        printf "<text x=\"%d\" y=\"%.1f\" text-anchor=\"end\">%.2f</text>\n", L - 4, Y(v, dtop) + 4, v
    }
    line(md, dtop, "#c05000", "")
    line(mx, dtop, "#c05000", " stroke-dasharray=\"4 3\"")
    line(e, etop, "#2050c0", "")
    printf "<text x=\"%d\" y=\"18\">mean (solid) and max (dashed) tip displacement / hair length; energy (blue, right, to its peak %.3g); angular velocity shaded (peak %g deg/s)</text>\n", L, emax, wmax
    printf "</svg>\n"
}
