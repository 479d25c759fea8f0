// Penalty kinds in an order of importance, beyond the paper
// (spec/beyond.md §1: KIND-2, KIND-4, KIND-5; §2: GAM-1).
//
// With kinds K = (k1, ..., km), most important first, a rule keeps one
// count Np_k per kind and has a level PL_k = Np_k / N for each; it is a
// penalty rule iff PL_k > gamma_k for some kind (KIND-4), and at a state
// without candidates the fallback takes the actions whose level vector
// (PL_k1, ..., PL_km) is least in the lexicographic order (KIND-5).
// Over the protocol a kind is a string, as `kind` in end_episode is
// (spec/conformance.md, VEC-18).
"use strict";

const { SpecError, isReal, show } = require("./errors");

// A gamma mapping: a JSON object (not null, not an array).
const isMapping = (x) => x !== null && typeof x === "object" && !Array.isArray(x);

// KIND-2: null (the paper's one kind), or a non-empty array of distinct
// kind names, each a string.
function checkKinds(kinds) {
  if (kinds === null) return null;
  const where = "$.config.kinds";
  if (!Array.isArray(kinds) || kinds.length === 0) {
    throw new SpecError("KIND-2", `${where}: kinds must be null or a non-empty array of kind names, not ${show(kinds)}`);
  }
  kinds.forEach((k, i) => {
    if (typeof k !== "string") throw new SpecError("KIND-2", `${where}[${i}]: a kind name must be a string, not ${show(k)}`);
  });
  if (new Set(kinds).size !== kinds.length) throw new SpecError("KIND-2", `${where}: the kinds must be distinct, not ${show(kinds)}`);
  return kinds.slice();
}

// KIND-2 (configuration) or GAM-1 (set_gamma): one cut per kind, in the
// order of `kinds`, from one number for every kind or a mapping whose keys
// are exactly the kinds; every cut in [0, 1].
function kindCuts(gamma, kinds, clause) {
  const cut = (g, where) => {
    if (!isReal(g) || g < 0 || g > 1) throw new SpecError(clause, `${where}: a cut must be a number in [0, 1], not ${show(g)}`);
    return g;
  };
  if (!isMapping(gamma)) return kinds.map(() => cut(gamma, "gamma"));
  const keys = Object.keys(gamma);
  const exact = keys.length === kinds.length && kinds.every((k) => Object.prototype.hasOwnProperty.call(gamma, k));
  if (!exact) throw new SpecError(clause, `gamma: a mapping must have exactly the kinds ${show(kinds)} as keys, not ${show(keys)}`);
  return kinds.map((k) => cut(gamma[k], `gamma[${show(k)}]`));
}

// Lexicographic comparison of two level vectors, most important kind first.
function compareVectors(a, b) {
  for (let j = 0; j < a.length; j++) {
    if (a[j] !== b[j]) return a[j] < b[j] ? -1 : 1;
  }
  return 0;
}

// KIND-5: per action, whether its level vector is the least (ties all
// true).  The levels are the floats Np_k / N, compared exactly (SEL-5).
function lexicographicLeast(vectors) {
  let least = vectors[0];
  for (const v of vectors) if (compareVectors(v, least) < 0) least = v;
  return vectors.map((v) => compareVectors(v, least) === 0);
}

module.exports = { isMapping, checkKinds, kindCuts, compareVectors, lexicographicLeast };
