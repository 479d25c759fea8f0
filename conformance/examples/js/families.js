// The core families of the conformance suite: each operation decodes a
// vector's input, checks it, calls the algorithm and encodes its output
// (spec/conformance.md §3, the table of families and operations).
"use strict";

const { SpecError, require: need, isReal, isCount, show } = require("./errors");
const enc = require("./encoding");
const { detourFreePath, detours, rationalRules } = require("./detours");
const { classify } = require("./classes");
const { checkMark, prjUnder, prjEpisodeUnder } = require("./prj");
const { penaltyLevel, checkGamma, isPenaltyRule, checkCounting, episodeCounts } = require("./penalty_level");
const { actionIndex, checkMode, penaltyAvoidingPolicy, sampleIndex } = require("./selection");
const { checkReward, checkRatio, psCredits, reinforce, satisfiesRationality } = require("./profit_sharing");

const { key, atom, rule, episode, ruleSet, map, values } = enc;
const IN = "$.input";

function object(x, clause, where) {
  need(x !== null && typeof x === "object" && !Array.isArray(x), clause, `${where}: expected an object, not ${show(x)}`);
  return x;
}

// --- detours, rational_rules, classify (DET-*, RAT-*) ---

function opDetours({ episode: e }) {
  const ep = episode(e, `${IN}.episode`);
  return { path: detourFreePath(ep), detours: detours(ep) };
}

function opRationalRules({ episode: e }) {
  return { rational: values(rationalRules(episode(e, `${IN}.episode`))) };
}

function opClassify({ episodes }) {
  const where = `${IN}.episodes`;
  need(Array.isArray(episodes), "EPI-1", `${where}: expected an array of {rules, outcome}, not ${show(episodes)}`);
  const decoded = episodes.map((item, i) => {
    object(item, "EPI-1", `${where}[${i}]`);
    const rules = episode(item.rules, `${where}[${i}].rules`); // checked whatever the outcome
    const outcome = item.outcome;
    need(outcome === "reward" || outcome === "penalty", "EPI-1", `${where}[${i}].outcome: an episode ends in "reward" or "penalty", not ${show(outcome)}`);
    return { rules, outcome };
  });
  const classes = classify(decoded);
  return { rational: values(classes.rational), irrational: values(classes.irrational()) };
}

// --- prj, prj_episode (PEN-*, PRJ-*, PRJE-*) ---

// PRJ-6: the mark (absent: "s2.1", VEC-18) and the rule sets it reads.
const orEmpty = (x) => (x === undefined ? [] : x);

function opPrj({ transitions, penalized, irrational, mark, rational, rewarded }) {
  const how = checkMark(mark === undefined ? "s2.1" : mark);
  const where = `${IN}.transitions`;
  need(Array.isArray(transitions), "PRJ-1", `${where}: expected an array of [rule, [state, ...]], not ${show(transitions)}`);
  const known = new Map();
  const successors = new Map();
  transitions.forEach((pair, i) => {
    need(Array.isArray(pair) && pair.length === 2, "PRJ-1", `${where}[${i}]: expected [rule, [state, ...]], not ${show(pair)}`);
    const r = rule(pair[0], `${where}[${i}][0]`);
    const k = key(r);
    need(!known.has(k), "VEC-9", `${where}[${i}][0]: the rule ${show(r)} is repeated`);
    known.set(k, r);
    successors.set(k, [...enc.atomSet(pair[1], `${where}[${i}][1]`, "PRJ-1").keys()]);
  });
  const pen = ruleSet(penalized, `${IN}.penalized`, "PRJ-1");
  const irr = ruleSet(irrational === undefined ? [] : irrational, `${IN}.irrational`, "PRJ-1");
  for (const m of [pen, irr]) for (const [k, r] of m) known.set(k, r); // PRJ-3
  const extra = {
    rational: ruleSet(orEmpty(rational), `${IN}.rational`, "PRJ-8"),
    rewarded: ruleSet(orEmpty(rewarded), `${IN}.rewarded`, "PRJ-7"),
  };
  const judgment = prjUnder(how, known, successors, pen, irr, extra);
  return { rules: values(judgment.rules), states: values(judgment.states) };
}

function opPrjEpisode({ episode: e, known_rules: known, penalty_rules: prior, irrational, mark, rational }) {
  const how = checkMark(mark === undefined ? "s2.1" : mark);
  const ep = episode(e, `${IN}.episode`);
  const judged = prjEpisodeUnder(
    how,
    ep,
    ruleSet(known, `${IN}.known_rules`, "PRJE-3"),
    ruleSet(prior === undefined ? [] : prior, `${IN}.penalty_rules`, "PRJE-3"),
    ruleSet(irrational === undefined ? [] : irrational, `${IN}.irrational`, "PRJE-3"),
    ruleSet(orEmpty(rational), `${IN}.rational`, "PRJE-8"),
  );
  return { judged: values(judged) };
}

// --- penalty_level (PL-*) ---

function opPenaltyLevel({ n_penalty: np, n_selected: n, gamma }) {
  const level = penaltyLevel(np, n);
  return { level, penalty_rule: isPenaltyRule(level, checkGamma(gamma)) };
}

function opEpisodeCounts({ episode: e, judged, counting }) {
  const ep = episode(e, `${IN}.episode`);
  const mode = counting === undefined ? "selections" : counting; // the default (VEC-18)
  const counts = episodeCounts(ep, ruleSet(judged, `${IN}.judged`, "PL-6"), checkCounting(mode));
  return { n: values(counts.n), np: values(counts.np) };
}

// --- selection (SEL-*) ---

function opPolicy(input) {
  const { actions, rational, penalty, weights, levels, mode } = input;
  const index = actionIndex(actions, `${IN}.actions`);
  const member = (a, where) => {
    atom(a, where);
    need(index.has(key(a)), "SEL-2", `${where}: ${show(a)} is not in the action set`);
    return a;
  };
  const rat = enc.set(rational, member, `${IN}.rational`, "SEL-2");
  const pen = enc.set(penalty, member, `${IN}.penalty`, "SEL-2");
  const weight = (w, where) => {
    need(isReal(w) && w >= 0, "SEL-3", `${where}: a weight must be a finite number >= 0, not ${show(w)}`);
    return w;
  };
  const level = (l, where) => {
    need(isReal(l) && l >= 0 && l <= 1, "SEL-5", `${where}: a penalty level must lie in [0, 1], not ${show(l)}`);
    return l;
  };
  const w = map(weights, member, weight, `${IN}.weights`, "SEL-3");
  const l = map(levels, member, level, `${IN}.levels`, "SEL-5");
  const at = (m, a) => (m.has(key(a)) ? m.get(key(a))[1] : 0); // a missing weight or level is 0
  const distribution = penaltyAvoidingPolicy(
    actions.map((a) => rat.has(key(a))),
    actions.map((a) => pen.has(key(a))),
    actions.map((a) => at(w, a)),
    actions.map((a) => at(l, a)),
    checkMode(mode === undefined ? "ps" : mode), // the default (VEC-18)
  );
  return { distribution };
}

function opSample({ actions, distribution, u }) {
  actionIndex(actions, `${IN}.actions`);
  need(Array.isArray(distribution) && distribution.length === actions.length, "SEL-6", `${IN}.distribution: one probability per action, not ${show(distribution)}`);
  distribution.forEach((p, i) => need(isReal(p) && p >= 0, "SEL-6", `${IN}.distribution[${i}]: a probability must be a finite number >= 0, not ${show(p)}`));
  need(distribution.some((p) => p > 0), "SEL-6", `${IN}.distribution: some action must have positive probability`);
  need(isReal(u) && u >= 0 && u < 1, "SEL-7", `${IN}.u: u must lie in [0, 1), not ${show(u)}`);
  return { action: actions[sampleIndex(distribution, u)] };
}

// --- ps_credits (PS-*) ---

// The length of an episode: a whole number (PS-1 counts positions) and at
// least 1 (EPI-2: an episode is never empty).
function checkLength(length) {
  need(Number.isSafeInteger(length), "PS-1", `${IN}.length: the episode length must be a whole number, not ${show(length)}`);
  need(length >= 1, "EPI-2", `${IN}.length: an episode is never empty, so its length must be >= 1, not ${show(length)}`);
  return length;
}

function opPsCredits({ length, reward, ratio }) {
  checkLength(length);
  return { credits: psCredits(length, checkReward(reward), checkRatio(ratio)) };
}

function opSatisfiesRationality({ credits, n_competing: L }) {
  need(Array.isArray(credits) && credits.length > 0, "PS-3", `${IN}.credits: expected a non-empty array, not ${show(credits)}`);
  credits.forEach((f, i) => need(isReal(f), "PS-3", `${IN}.credits[${i}]: a credit must be a finite number, not ${show(f)}`));
  need(isCount(L), "PS-3", `${IN}.n_competing: L must be a whole number >= 0, not ${show(L)}`);
  return { rational: satisfiesRationality(credits, L) };
}

function opReinforce({ weights, episode: e, reward, ratio }) {
  const number = (w, where) => {
    need(isReal(w), "PS-5", `${where}: a weight must be a finite number, not ${show(w)}`);
    return w;
  };
  const table = map(weights, rule, number, `${IN}.weights`, "PS-5");
  const ep = episode(e, `${IN}.episode`);
  const rules = new Map([...table].map(([k, [r]]) => [k, r]));
  for (const r of ep) rules.set(key(r), r);
  const plain = new Map([...table].map(([k, [, w]]) => [k, w]));
  reinforce(plain, ep.map((r) => key(r)), checkReward(reward), checkRatio(ratio));
  return { weights: [...plain].map(([k, w]) => [rules.get(k), w]) };
}

// family -> operation -> function(input) -> output
const FAMILIES = {
  detours: { detours: opDetours },
  rational_rules: { rational_rules: opRationalRules },
  classify: { classify: opClassify },
  prj: { prj: opPrj },
  prj_episode: { prj_episode: opPrjEpisode },
  penalty_level: { penalty_level: opPenaltyLevel, episode_counts: opEpisodeCounts },
  selection: { policy: opPolicy, sample: opSample },
  ps_credits: { ps_credits: opPsCredits, satisfies_rationality: opSatisfiesRationality, reinforce: opReinforce },
};

// The operation of a `run` request, or null if not implemented.
function operation(family, op) {
  const ops = Object.prototype.hasOwnProperty.call(FAMILIES, family) ? FAMILIES[family] : null;
  return ops && Object.prototype.hasOwnProperty.call(ops, op) ? ops[op] : null;
}

// Run one core vector's input.
function run(family, op, input) {
  const f = operation(family, op);
  if (f === null) throw new SpecError("VEC-1", `no operation ${show(op)} in family ${show(family)}`);
  return f(object(input, "VEC-1", IN));
}

module.exports = { FAMILIES, operation, run };
