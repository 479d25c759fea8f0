// Improved PARP: PRJ[episode] judgments counted into penalty levels
// PL = Np / N, cut at gamma, with the penalty-avoiding policy
// (spec/learners.md §6: IPARP-1..IPARP-7; spec/core.md PL-*, SEL-*; L-7).
//
// Beyond the paper (spec/beyond.md): with `kinds` a rule keeps one Np per
// kind and each kind its own cut (KIND-1..KIND-5), and `setGamma` changes
// the cut between two decisions (GAM-1..GAM-3).  Without kinds it is the
// paper's learner exactly (KIND-1).
"use strict";

const { SpecError, show } = require("../errors");
const { key } = require("../encoding");
const { Classes } = require("../classes");
const { checkMark, prjEpisodeUnder } = require("../prj");
const { checkGamma, checkCounting, episodeCounts, isPenaltyRule, penaltyLevel } = require("../penalty_level");
const { checkMode, penaltyAvoidingPolicy } = require("../selection");
const { isMapping, checkKinds, kindCuts, lexicographicLeast } = require("../kinds");
const { Agent, configure, checkKnown } = require("./agent");
const { PS_FIELDS, ratioOf, Weights } = require("./weights");

class ImprovedPARP extends Agent {
  constructor(actions, given) {
    super(actions);
    this.config = configure(
      {
        ...PS_FIELDS,
        gamma: [0.8, (g) => g], // checked below, with the kinds (IPARP-7, PL-4, KIND-2)
        selection: ["ps", (x) => checkMode(x, "IPARP-4", "$.config.selection")],
        counting: ["selections", checkCounting],
        kinds: [null, checkKinds], // KIND-2
        mark: ["s2.1", (x) => checkMark(x, "$.config.mark")], // PRJ-6
        known: ["actions", checkKnown], // KNOW-1, KNOW-3
      },
      given,
      "ImprovedPARP",
    );
    this.kinds = this.config.kinds;
    this.cuts = this.checkCut(this.config.gamma, "KIND-2");
    this.weights = new Weights(ratioOf(this.config, this.M));
    this.classes = new Classes();
    this.rules = new Map(); // rule key -> rule, the rules of N > 0
    this.n = new Map(); // rule key -> N (PL-5)
    // rule key -> Np (PL-6, PL-7): one table, or one per kind (KIND-3)
    this.np = (this.kinds || [null]).map(() => new Map());
  }

  // The cut of each kind (one, without kinds) from what `gamma` accepts:
  // a number in [0, 1] (PL-4), or with kinds a mapping kind -> cut
  // (KIND-2); `clause` is the one a refusal names.
  checkCut(gamma, clause) {
    if (this.kinds !== null) return kindCuts(gamma, this.kinds, clause);
    if (isMapping(gamma)) throw new SpecError(clause, `gamma: a mapping kind -> cut needs kinds, not ${show(gamma)}`);
    if (clause === "GAM-1") return kindCuts(gamma, [null], clause);
    return [checkGamma(gamma)];
  }

  // GAM-1, GAM-2: a new cut between two decisions; nothing else changes,
  // and a value the configuration would refuse leaves the agent as it was.
  setGamma(gamma) {
    this.cuts = this.checkCut(gamma, "GAM-1");
  }

  // PL_k of a rule for the kind of index j (PL-1).
  level(k, j = 0) {
    return penaltyLevel(this.np[j].get(k) || 0, this.n.get(k) || 0);
  }

  // PL-3; with kinds, PL_k > gamma_k for some kind (KIND-4).
  isPenalty(k) {
    return this.cuts.some((cut, j) => isPenaltyRule(this.level(k, j), cut));
  }

  // IPARP-1: N grows at once.
  selected(r) {
    const k = key(r);
    this.rules.set(k, r);
    this.n.set(k, (this.n.get(k) || 0) + 1);
  }

  // KIND-3: with kinds a penalty names one of them, checked before
  // anything changes.
  checkEnd(outcome, kind) {
    if (this.kinds === null || outcome !== "penalty") return;
    if (!this.kinds.includes(kind)) {
      throw new SpecError("KIND-3", `$.kind: a penalty must name one of the kinds ${show(this.kinds)}, not ${show(kind)}`);
    }
  }

  // IPARP-3.
  learnReward(ep) {
    this.weights.reinforce(ep, this.config.reward);
    this.classes.addRewardEpisode(ep);
  }

  // IPARP-2, KIND-3, GAM-3: judge with the rules of PL_k > gamma_k (the
  // penalty's kind alone, the cut in force now) as prior penalty rules,
  // and grow that kind's Np only.
  learnPenalty(ep, kind) {
    const j = this.kinds === null ? 0 : this.kinds.indexOf(kind);
    const prior = new Map();
    for (const [k, r] of this.rules) if (isPenaltyRule(this.level(k, j), this.cuts[j])) prior.set(k, r);
    const known = this.knownAt(ep, this.config.known, this.rules); // KNOW-1, KNOW-3a; with kinds too (B-1)
    const { mark } = this.config; // PRJ-6: Fig. 2 as written reads the rational rules (PRJE-8)
    const judged = prjEpisodeUnder(mark, ep, known, prior, this.classes.irrational(), this.classes.rational);
    const np = this.np[j];
    for (const [k, [, increment]] of episodeCounts(ep, judged, this.config.counting).np) {
      np.set(k, (np.get(k) || 0) + increment);
    }
  }

  // IPARP-4; with kinds, the fallback is the lexicographically least
  // level vector (KIND-5), handed to SEL-5 as levels 0 (least) and 1.
  distribution(observation) {
    const keys = this.rowKeys(observation);
    const levels =
      this.kinds === null
        ? keys.map((k) => this.level(k))
        : lexicographicLeast(keys.map((k) => this.kinds.map((_, j) => this.level(k, j)))).map((least) => (least ? 0 : 1));
    return penaltyAvoidingPolicy(
      keys.map((k) => this.classes.isRational(k)),
      keys.map((k) => this.isPenalty(k)),
      this.weights.row(keys),
      levels,
      this.config.selection,
    );
  }
}

module.exports = { ImprovedPARP };
