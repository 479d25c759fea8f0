// The Wilson score interval of PARP's penalty probability
// (spec/learners.md PARP-7, interpretation L-3).  The policy compares the
// interval's lower bound by default (level="wilson-lower", PARP-4b), or,
// under level="point", the estimate k/n (PARP-4); the whole interval is
// for inspection.
//
// For k successes in n trials at confidence c, with p = k/n and z the
// standard normal quantile of 1/2 + c/2 (the two-sided interval):
//   (p + z^2/2n -+ z sqrt(p(1-p)/n + z^2/4n^2)) / (1 + z^2/n),
// and [0, 1] for n = 0 (nothing is known).
"use strict";

const { require: need, isReal, show } = require("./errors");

// The standard normal quantile, by Wichura's algorithm AS241 (PPND16,
// Applied Statistics 37 (1988) 477-484), accurate to about 1e-16: the
// common choice (Python's statistics.NormalDist, R's qnorm).  The
// coefficients are the published ones (as in CPython).
function poly(coefficients, x) {
  let value = 0;
  for (const c of coefficients) value = value * x + c;
  return value;
}

const CENTRAL = {
  num: [2509.0809287301226727, 33430.575583588128105, 67265.770927008700853, 45921.953931549871457,
    13731.693765509461125, 1971.5909503065514427, 133.14166789178437745, 3.387132872796366608],
  den: [5226.495278852854561, 28729.085735721942674, 39307.89580009271061, 21213.794301586595867,
    5394.1960214247511077, 687.1870074920579083, 42.313330701600911252, 1.0],
};
const INTERMEDIATE = {
  num: [7.7454501427834140764e-4, 0.0227238449892691845833, 0.24178072517745061177, 1.27045825245236838258,
    3.64784832476320460504, 5.7694972214606914055, 4.6303378461565452959, 1.42343711074968357734],
  den: [1.05075007164441684324e-9, 5.475938084995344946e-4, 0.0151986665636164571966, 0.14810397642748007459,
    0.68976733498510000455, 1.6763848301838038494, 2.05319162663775882187, 1.0],
};
const FAR = {
  num: [2.01033439929228813265e-7, 2.71155556874348757815e-5, 0.0012426609473880784386, 0.026532189526576123093,
    0.29656057182850489123, 1.7848265399172913358, 5.4637849111641143699, 6.6579046435011037772],
  den: [2.04426310338993978564e-15, 1.4215117583164458887e-7, 1.8463183175100546818e-5, 7.868691311456132591e-4,
    0.0148753612908506148525, 0.13692988092273580531, 0.59983220655588793769, 1.0],
};

// z with Phi(z) = q, for q in (0, 1).
function normalQuantile(q) {
  const d = q - 0.5;
  if (Math.abs(d) <= 0.425) {
    const r = 0.180625 - d * d;
    return (poly(CENTRAL.num, r) * d) / poly(CENTRAL.den, r);
  }
  let r = Math.sqrt(-Math.log(d <= 0 ? q : 1 - q));
  const table = r <= 5 ? INTERMEDIATE : FAR;
  r -= r <= 5 ? 1.6 : 5;
  const x = poly(table.num, r) / poly(table.den, r);
  return d < 0 ? -x : x;
}

// PARP's confidence: a number strictly between 0 and 1.
function checkConfidence(confidence) {
  need(isReal(confidence) && confidence > 0 && confidence < 1, "PARP-7", `$.config.confidence: must lie in (0, 1), not ${show(confidence)}`);
  return confidence;
}

const zOf = new Map();

// The z of a two-sided interval at `confidence`, cached.
function zScore(confidence) {
  if (!zOf.has(confidence)) zOf.set(confidence, normalQuantile(0.5 + confidence / 2));
  return zOf.get(confidence);
}

// [lower, upper] of the Wilson interval for k of n.  Since
// (centre - spread)(centre + spread) = p^2 (1 + z^2/n), the lower bound is
// p^2 / (centre + spread), which does not cancel: exactly 0 at k = 0.  The
// upper bound is clamped to 1 against rounding (the interval lies in [0, 1]).
function wilsonInterval(k, n, confidence) {
  if (n === 0) return [0, 1];
  const z = zScore(confidence);
  const p = k / n;
  const z2 = z * z;
  const centre = p + z2 / (2 * n);
  const spread = z * Math.sqrt((p * (1 - p)) / n + z2 / (4 * n * n));
  return [(p * p) / (centre + spread), Math.min(1, (centre + spread) / (1 + z2 / n))];
}

module.exports = { normalQuantile, checkConfidence, zScore, wilsonInterval };
