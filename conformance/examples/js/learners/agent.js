// What every learner shares: the action set, the episode under way, the
// checks of the agent interface, and its configuration
// (spec/learners.md §1: AG-1..AG-5, AG-9, AG-10; interpretation L-1).
//
// A learner subclass defines `distribution(observation)` (an array in
// action-set order, AG-2), and may define `selected(rule)` (called by
// `take`), `checkEnd(outcome, kind)` (called before anything changes),
// `learnReward(episode)` and `learnPenalty(episode, kind)`.
// Tables are keyed by rule keys (encoding.key of [observation, action]);
// an observation never seen is a blank row (L-1).
"use strict";

const { SpecError, show } = require("../errors");
const { key, atom } = require("../encoding");
const { actionIndex } = require("../selection");

class Agent {
  constructor(actions) {
    this.index = actionIndex(actions, "$.actions"); // SEL-1, AG-10
    this.actions = actions.slice();
    this.episode = []; // the rules selected since the last outcome (EPI-3)
  }

  get M() {
    return this.actions.length;
  }

  // The rule keys of the observation's M actions, in action-set order.
  rowKeys(observation) {
    return this.actions.map((a) => key([observation, a]));
  }

  // KNOW-1, KNOW-3: the rules known at the states of `ep`, a Map rule key
  // -> rule.  "actions" (the default): every action at each of them;
  // "selected": the rules of `selectedRules` (a Map) there.
  knownAt(ep, reading, selectedRules) {
    const known = new Map();
    for (const [s] of ep) {
      for (const a of this.actions) {
        const k = key([s, a]);
        if (reading === "actions" || selectedRules.has(k)) known.set(k, [s, a]);
      }
    }
    return known;
  }

  // AG-2: the distribution at `observation`; never changes the agent.
  policy(observation) {
    return this.distribution(atom(observation, "$.observation"));
  }

  // AG-4: record `action` as selected at `observation`.
  take(observation, action) {
    atom(observation, "$.observation");
    atom(action, "$.action");
    if (!this.index.has(key(action))) {
      throw new SpecError("AG-4", `$.action: ${show(action)} is not in the action set ${show(this.actions)}`);
    }
    const r = [observation, action];
    this.episode.push(r);
    this.selected(r);
  }

  // AG-5: learn from the episode under way and start an empty one (EPI-3).
  endEpisode(outcome, kind) {
    if (outcome !== "reward" && outcome !== "penalty") {
      throw new SpecError("AG-5", `$.outcome: the outcome must be "reward" or "penalty", not ${show(outcome)}`);
    }
    this.checkEnd(outcome, kind === undefined ? null : kind);
    if (kind !== undefined && kind !== null && typeof kind !== "string") {
      throw new SpecError("AG-5", `$.kind: a penalty kind must be a string or null, not ${show(kind)}`);
    }
    if (this.episode.length === 0) throw new SpecError("AG-5", "end_episode with no rule selected since the last outcome");
    const ep = this.episode;
    this.episode = [];
    if (outcome === "reward") this.learnReward(ep);
    else this.learnPenalty(ep, kind === undefined ? null : kind);
  }

  selected() {}

  // A learner's own checks of an end, before anything changes (KIND-3).
  checkEnd() {}

  learnReward() {}

  learnPenalty() {}
}

// AG-9: a configuration from `given`, every field checked; a field not
// given takes its default, a field the learner does not have is refused (AG-9b).
//   fields  {name: [default, check]}, check(value) -> value or throws
function configure(fields, given, learner) {
  if (given === null || typeof given !== "object" || Array.isArray(given)) {
    throw new SpecError("AG-9b", `$.config: a configuration must be an object, not ${show(given)}`);
  }
  for (const name of Object.keys(given)) {
    if (!Object.prototype.hasOwnProperty.call(fields, name)) {
      throw new SpecError("AG-9b", `$.config.${name}: ${learner} has no such field (it has ${Object.keys(fields).join(", ") || "none"})`);
    }
  }
  const config = {};
  for (const [name, [fallback, check]] of Object.entries(fields)) {
    config[name] = check(Object.prototype.hasOwnProperty.call(given, name) ? given[name] : fallback);
  }
  return Object.freeze(config);
}

// KNOW-3: the reading of the known rules, "actions" (KNOW-1) or "selected".
function checkKnown(value) {
  if (value !== "actions" && value !== "selected") {
    throw new SpecError("KNOW-3", `$.config.known: must be "actions" or "selected", not ${show(value)}`);
  }
  return value;
}

module.exports = { Agent, configure, checkKnown };
