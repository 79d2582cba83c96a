# Sourced by the scripts that drive every FMU through a C host: what the
# host needs of a model description (FMI 2.0 or 3.0, our own writer's: one
# variable start tag per line).
# fmu_roles MD prints "IN1 IN2 OUT1 OUT2 DERIVS": the value references of the
# first two Real inputs (the drive, v or F_absorber, and the second input)
# and of the first two Real outputs, and 1 if the FMU offers input and
# output derivatives (maxOutputDerivativeOrder > 0), else 0.
fmu_roles() {
  awk 'function attr(k) { return match($0, " " k "=\"[^\"]*\"") ? substr($0, RSTART + length(k) + 3, RLENGTH - length(k) - 4) : "" }
    /maxOutputDerivativeOrder=/ { derivs = attr("maxOutputDerivativeOrder") > 0 }
    /<ScalarVariable / { vr = attr("valueReference"); c = attr("causality"); next }
    /<Float64 / { vr = attr("valueReference"); c = attr("causality") }
    /<Real[ \/>]/ || /<Float64 / { if (c == "input" && ni < 2) ins[ni++] = vr; if (c == "output" && no < 2) outs[no++] = vr }
    { c = "" }
    END { if (ni < 2 || no < 2) exit 1; print ins[0], ins[1], outs[0], outs[1], derivs + 0 }' "$1"
}
# me_roles MD (an FMI 2.0 description) prints "NZ STATES DERIVATIVES": the
# number of event indicators, and the value references of the continuous
# states and of their derivatives, in the order of <Derivatives>, each a
# comma-separated list (indices mapped to value references).
me_roles() {
  awk 'function attr(k) { return match($0, " " k "=\"[^\"]*\"") ? substr($0, RSTART + length(k) + 3, RLENGTH - length(k) - 4) : "" }
    /numberOfEventIndicators=/ { nz = attr("numberOfEventIndicators") }
    /<ScalarVariable / { vr[++i] = attr("valueReference") }
    /<Real / && / derivative=/ { of[i] = attr("derivative") }
    /<Derivatives>/ { in_d = 1 }
    /<\/Derivatives>/ { in_d = 0 }
    in_d && /<Unknown / { k = attr("index"); s = s sep vr[of[k]]; d = d sep vr[k]; sep = "," }
    END { if (d == "") exit 1; print nz + 0, s, d }' "$1"
}
