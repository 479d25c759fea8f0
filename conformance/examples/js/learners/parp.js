// PARP, the Penalty Avoiding Rational Policy making algorithm: PRJ over
// every stored transition, PS[+] among the safe rational rules, and the
// least penalty level (k/n, or its Wilson lower bound) when there is none
// (spec/learners.md §4: PARP-1..PARP-7; interpretation L-3).
"use strict";

const { key } = require("../encoding");
const { SpecError, show } = require("../errors");
const { Classes } = require("../classes");
const { checkMark, prjUnder } = require("../prj");
const { checkMode, penaltyAvoidingPolicy } = require("../selection");
const { checkConfidence, wilsonInterval } = require("../wilson");
const { Agent, configure, checkKnown } = require("./agent");
const { PS_FIELDS, ratioOf, Weights } = require("./weights");

// PARP-4, L-3: the penalty level of a rule with `penalties` of its `trials`
// recorded consequences ending in a penalty or a current penalty state,
// read as `reading` says (PARP-4a): under "wilson-lower", the default, the
// lower bound of the Wilson score interval of k in n at `confidence`
// (PARP-4b), under "point" the estimate k/n (PARP-4); 0 for an untried
// rule under both, and 0 exactly when k = 0, so that the rules that are
// not penalty rules all have level 0 and are chosen first.  This is the
// one place the level's reading lives.  A double division is correctly
// rounded, so equal ratios are equal levels, compared exactly.
function parpLevel(penalties, trials, reading = "wilson-lower", confidence = 0.95) {
  if (reading === "wilson-lower") return wilsonInterval(penalties, trials, confidence)[0];
  return trials === 0 ? 0 : penalties / trials;
}

// PARP-4a: the reading of the level, "wilson-lower" (PARP-4b, the default
// when the config has no level, L-3) or "point" (PARP-4).
function checkLevel(value) {
  if (value !== "wilson-lower" && value !== "point") {
    throw new SpecError("PARP-4a", `$.config.level: must be "wilson-lower" or "point", not ${show(value)}`);
  }
  return value;
}

class PARP extends Agent {
  constructor(actions, given) {
    super(actions);
    this.config = configure(
      {
        ...PS_FIELDS,
        confidence: [0.95, checkConfidence],
        selection: ["ps", (x) => checkMode(x, "PARP-3", "$.config.selection")],
        mark: ["s2.1", (x) => checkMark(x, "$.config.mark")], // PRJ-6
        known: ["actions", checkKnown], // KNOW-1, KNOW-3
        level: ["wilson-lower", checkLevel], // PARP-4a, PARP-4b: the default
      },
      given,
      "PARP",
    );
    this.weights = new Weights(ratioOf(this.config, this.M));
    this.classes = new Classes();
    // rule key -> rule: the rules of ended episodes (PARP-1) and, under
    // known="actions", every action at their states (KNOW-1), an untried
    // one with no successor
    this.known = new Map();
    this.next = new Map(); // rule key -> Map state key -> count (PARP-1)
    this.outcomes = new Map(); // rule key -> {reward, penalty} counts (PARP-1)
    this.penalized = new Map(); // the last rules of penalty-ended episodes (PARP-2)
    this.judgment = { rules: new Map(), states: new Map() };
  }

  // PARP-1: store the episode's transitions and its outcome.
  store(ep, outcome) {
    if (this.config.known === "actions") for (const [k, r] of this.knownAt(ep, "actions")) this.known.set(k, r);
    ep.forEach((r, i) => {
      const k = key(r);
      this.known.set(k, r);
      if (i + 1 < ep.length) {
        if (!this.next.has(k)) this.next.set(k, new Map());
        const counts = this.next.get(k);
        const s = key(ep[i + 1][0]);
        counts.set(s, (counts.get(s) || 0) + 1);
      }
    });
    const last = key(ep[ep.length - 1]);
    if (!this.outcomes.has(last)) this.outcomes.set(last, { reward: 0, penalty: 0 });
    this.outcomes.get(last)[outcome] += 1;
  }

  // PARP-2: judge everything stored again, under the configured mark
  // (PRJ-6): Fig. 2 as written reads the rational rules (PRJ-8); Fig. 2's
  // second clause the rules that are not closed, the rewarded ones and,
  // never selected, the untried ones (PRJ-7, KNOW-2).
  judge() {
    const successors = new Map();
    for (const [k, counts] of this.next) successors.set(k, [...counts.keys()]);
    const open = new Map();
    for (const [k, r] of this.known) {
      const outcomes = this.outcomes.get(k);
      if ((outcomes && outcomes.reward > 0) || (!outcomes && !this.next.has(k))) open.set(k, r);
    }
    const extra = { rational: this.classes.rational, rewarded: open };
    this.judgment = prjUnder(this.config.mark, this.known, successors, this.penalized, this.classes.irrational(), extra);
  }

  learnReward(ep) {
    this.store(ep, "reward");
    this.weights.reinforce(ep, this.config.reward); // PARP-5
    this.classes.addRewardEpisode(ep);
    this.judge();
  }

  learnPenalty(ep) {
    this.store(ep, "penalty");
    const last = ep[ep.length - 1];
    this.penalized.set(key(last), last);
    this.judge();
  }

  // PARP-4: [k, n], the recorded consequences n of rule k and, of them,
  // the penalties and the transitions into current penalty states.
  counts(k) {
    const outcomes = this.outcomes.get(k) || { reward: 0, penalty: 0 };
    let trials = outcomes.reward + outcomes.penalty;
    let penalties = outcomes.penalty;
    for (const [s, count] of this.next.get(k) || []) {
      trials += count;
      if (this.judgment.states.has(s)) penalties += count;
    }
    return [penalties, trials];
  }

  level(k) {
    return parpLevel(...this.counts(k), this.config.level, this.config.confidence);
  }

  // PARP-7: the Wilson score interval around the level, for inspection only
  // (the policy compares levels; the protocol does not ask for this).
  penaltyInterval(k) {
    return wilsonInterval(...this.counts(k), this.config.confidence);
  }

  // PARP-3, PARP-4 through SEL-2..SEL-5.
  distribution(observation) {
    const keys = this.rowKeys(observation);
    return penaltyAvoidingPolicy(
      keys.map((k) => this.classes.isRational(k)),
      keys.map((k) => this.judgment.rules.has(k)),
      this.weights.row(keys),
      keys.map((k) => this.level(k)),
      this.config.selection,
    );
  }
}

module.exports = { PARP, parpLevel, checkLevel };
