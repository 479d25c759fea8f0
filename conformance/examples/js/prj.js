// Penalty rules and penalty states: PRJ and PRJ[episode]
// (spec/core.md §5-§7: PEN-1..PEN-4, PRJ-1..PRJ-8, PRJE-1..PRJE-8; I-3, I-4),
// under the three state marks of PRJ-6: "s2.1" (PEN-2, PRJE-3), Fig. 2 as
// written "fig2-literal" (PRJ-8, PRJE-8) and Fig. 2's second clause alone
// "fig2-closed" (PRJ-7, PRJE-7).
//
// Both are the least fixpoint of PEN-1 and PEN-2, computed literally: start
// with no marks, derive the penalty states, re-derive the penalty rules,
// until nothing changes.  The step is monotone, so the iteration only adds
// rules and stops at the least fixpoint (Knaster-Tarski).  Rules and states
// are handled by their keys (encoding.key); `known` maps a rule's key to
// the rule.
"use strict";

const { key } = require("./encoding");
const { SpecError, show } = require("./errors");

// PRJ-6: the three marks; any other name is refused.
const MARKS = ["s2.1", "fig2-literal", "fig2-closed"];
function checkMark(mark, where = "$.input.mark") {
  if (!MARKS.includes(mark)) {
    throw new SpecError("PRJ-6", `${where}: the mark must be one of ${MARKS.join(", ")}, not ${show(mark)}`);
  }
  return mark;
}

// PRJ-8, PRJE-8: under Fig. 2 as written a state is safe only by an
// unmarked rational rule, so every known rule that is not rational counts
// as irrational (a Set of rule keys); rational and irrational are disjoint.
function notRational(known, rational, irrational, clause) {
  for (const k of rational.keys()) {
    if (irrational.has(k)) throw new SpecError(clause, `the rule ${k} is given as rational and as irrational`);
  }
  return new Set([...known.keys()].filter((k) => !rational.has(k)));
}

// PEN-2, PEN-3: the states at which some rule is known and every known rule
// is marked or irrational, as a Map state key -> state.  An unclassified or
// rational rule that is not marked keeps its state safe (PEN-4).
function penaltyStates(known, marked, irrational) {
  const safe = new Set();
  const seen = new Map();
  for (const [k, [s]] of known) {
    seen.set(key(s), s);
    if (!marked.has(k) && !irrational.has(k)) safe.add(key(s));
  }
  const out = new Map();
  for (const [ks, s] of seen) if (!safe.has(ks)) out.set(ks, s);
  return out;
}

// PRJ-2: the least fixpoint over all recorded transitions.
//   known       Map rule key -> rule (PRJ-3: keys of transitions, penalized, irrational)
//   successors  Map rule key -> iterable of state keys (a known rule absent leads nowhere)
//   penalized   Map rule key -> rule, the directly penalised rules (PEN-1)
//   irrational  Map or Set of rule keys
// Returns {rules: Map key -> rule, states: Map state key -> state}.
function prj(known, successors, penalized, irrational) {
  let rules = new Map();
  for (;;) {
    const states = penaltyStates(known, rules, irrational);
    const next = new Map(penalized);
    for (const [k, r] of known) {
      for (const s of successors.get(k) || []) {
        if (states.has(s)) {
          next.set(k, r);
          break;
        }
      }
    }
    if (next.size === rules.size) return { rules, states };
    rules = next;
  }
}

// PRJ-7: Fig. 2's second clause.  The state mark is its own least fixpoint
// (a state is marked iff every rule known there is irrational or closed:
// not rewarded, and every successor marked, none recorded counting as all
// marked), and the rule mark is PEN-1's over those states.
function prjClosed(known, successors, penalized, irrational, rewarded) {
  let states = new Map();
  for (;;) {
    const closed = new Set();
    for (const k of known.keys()) {
      if (!rewarded.has(k) && (successors.get(k) || []).every((s) => states.has(s))) closed.add(k);
    }
    const next = penaltyStates(known, closed, irrational);
    if (next.size === states.size) break;
    states = next;
  }
  const rules = new Map(penalized);
  for (const [k, r] of known) if ((successors.get(k) || []).some((s) => states.has(s))) rules.set(k, r);
  return { rules, states };
}

// PRJ under `mark` (PRJ-6); `extra` holds `rational` (fig2-literal) and
// `rewarded` (fig2-closed), each a Map key -> rule, known rules too.
function prjUnder(mark, known, successors, penalized, irrational, extra) {
  if (mark === "fig2-literal") {
    const all = new Map([...known, ...extra.rational]);
    return prj(all, successors, penalized, notRational(all, extra.rational, irrational, "PRJ-8"));
  }
  if (mark === "fig2-closed") {
    return prjClosed(new Map([...known, ...extra.rewarded]), successors, penalized, irrational, extra.rewarded);
  }
  return prj(known, successors, penalized, irrational);
}

// PRJE-1..PRJE-4: the rules of a penalty-ended episode judged penalty rules
// in this run.  The last rule is judged (PRJE-1); rule i is judged if the
// state of rule i + 1 is a penalty state (PRJE-2), where every known rule
// counts with its irrational flag and with its prior status (`prior`, the
// agent's current penalty rules) or this run's judgment (PRJE-3).  Only
// this episode's transitions are used (PRJE-5).
//   ep  decoded episode;  known, prior, irrational  Map rule key -> rule
// (the rules of `ep`, `prior` and `irrational` are known as well).
// Returns Map key -> rule, the judged rules only (PRJE-4).
function prjEpisode(ep, known, prior, irrational) {
  const all = new Map(known);
  for (const [k, r] of prior) all.set(k, r);
  for (const [k, r] of irrational) all.set(k, r);
  for (const r of ep) all.set(key(r), r);
  const last = ep[ep.length - 1];
  let judged = new Map([[key(last), last]]);
  for (;;) {
    const marked = new Map([...prior, ...judged]);
    const states = penaltyStates(all, marked, irrational);
    const next = new Map([[key(last), last]]);
    for (let i = 0; i + 1 < ep.length; i++) {
      if (states.has(key(ep[i + 1][0]))) next.set(key(ep[i]), ep[i]);
    }
    if (next.size === judged.size) return judged;
    judged = next;
  }
}

// PRJE-7: Fig. 2's second clause on the episode's own transitions: a state
// is marked iff every rule known there is irrational, a prior penalty
// rule, or a rule of the episode all of whose successors in the episode are
// marked (the last rule's penalty is a marked successor); least fixpoint.
function prjEpisodeClosed(ep, known, prior, irrational) {
  const all = new Map([...known, ...prior, ...irrational]);
  for (const r of ep) all.set(key(r), r);
  const succ = new Map(); // rule key -> state keys after it in the episode, null for the penalty
  ep.forEach((r, i) => {
    const k = key(r);
    if (!succ.has(k)) succ.set(k, []);
    succ.get(k).push(i + 1 < ep.length ? key(ep[i + 1][0]) : null);
  });
  let states = new Map();
  for (;;) {
    const dead = new Set(prior.keys());
    for (const [k, after] of succ) if (after.every((s) => s === null || states.has(s))) dead.add(k);
    const next = penaltyStates(all, dead, irrational);
    if (next.size === states.size) break;
    states = next;
  }
  const last = ep[ep.length - 1];
  const judged = new Map([[key(last), last]]);
  for (let i = 0; i + 1 < ep.length; i++) if (states.has(key(ep[i + 1][0]))) judged.set(key(ep[i]), ep[i]);
  return judged;
}

// PRJ[episode] under `mark` (PRJ-6); `rational` is read under fig2-literal.
function prjEpisodeUnder(mark, ep, known, prior, irrational, rational) {
  if (mark === "fig2-literal") {
    const all = new Map([...known, ...prior, ...irrational, ...rational]);
    for (const r of ep) all.set(key(r), r);
    const dead = new Map([...all].filter(([k]) => notRational(all, rational, irrational, "PRJE-8").has(k)));
    return prjEpisode(ep, all, prior, dead);
  }
  if (mark === "fig2-closed") return prjEpisodeClosed(ep, known, prior, irrational);
  return prjEpisode(ep, known, prior, irrational);
}

module.exports = { MARKS, checkMark, penaltyStates, prj, prjClosed, prjUnder, prjEpisode, prjEpisodeClosed, prjEpisodeUnder };
