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
