// PAPS, the Penalty Avoiding Profit Sharing: PRJ[episode] marks penalty
// rules for good, PS[+] among the unmarked rules, the least PS[-] weight
// when all are marked (spec/learners.md §5: PAPS-1..PAPS-5; L-4).
"use strict";

const { key } = require("../encoding");
const { Classes } = require("../classes");
const { checkMark, prjEpisodeUnder } = require("../prj");
const { roulette, uniformOverLeast } = require("../selection");
const { Agent, configure, checkKnown } = require("./agent");
const { PS_FIELDS, ratioOf, Weights, positive } = require("./weights");

class PAPS extends Agent {
  constructor(actions, given) {
    super(actions);
    this.config = configure(
      {
        ...PS_FIELDS,
        penalty: [1.0, positive("penalty")],
        mark: ["s2.1", (x) => checkMark(x, "$.config.mark")], // PRJ-6
        known: ["actions", checkKnown], // KNOW-1, KNOW-3
      },
      given,
      "PAPS",
    );
    const ratio = ratioOf(this.config, this.M); // L-4: PS[-] uses PS[+]'s ratio
    this.plus = new Weights(ratio);
    this.minus = new Weights(ratio);
    this.classes = new Classes(); // for PRJE-3's irrational flags
    this.known = new Map(); // rule key -> rule, every rule it has selected (known under KNOW-3)
    this.marked = new Map(); // rule key -> rule, judged once, marked for good
  }

  selected(r) {
    this.known.set(key(r), r);
  }

  // PAPS-2: PS[+] by rewards; the classes follow RAT-2, RAT-3.
  learnReward(ep) {
    this.plus.reinforce(ep, this.config.reward);
    this.classes.addRewardEpisode(ep);
  }

  // PAPS-1, PAPS-2: PRJ[episode] with the marks as prior penalty rules;
  // PS[-] with the penalty magnitude.
  learnPenalty(ep) {
    const known = this.knownAt(ep, this.config.known, this.known); // KNOW-1, KNOW-3
    const { mark } = this.config; // PRJ-6: Fig. 2 as written reads the rational rules (PRJE-8)
    const judged = prjEpisodeUnder(mark, ep, known, this.marked, this.classes.irrational(), this.classes.rational);
    for (const [k, r] of judged) this.marked.set(k, r);
    this.minus.reinforce(ep, this.config.penalty);
  }

  // PAPS-3, PAPS-4.
  distribution(observation) {
    const keys = this.rowKeys(observation);
    const unmarked = keys.map((k) => !this.marked.has(k));
    if (unmarked.some(Boolean)) return roulette(this.plus.row(keys), unmarked);
    return uniformOverLeast(this.minus.row(keys));
  }
}

module.exports = { PAPS };
