#!/usr/bin/env node
// An independent implementation of four xol core families in JavaScript,
// behind the xol conformance protocol (spec/conformance.md, Protocol):
// detours, rational_rules, prj and prj_episode, written from spec/core.md.
// Every other request is answered "skipped" with a reason.
//
// Run:  xol conform --impl "node conformance/examples/xol_adapter.js"
//
// States and actions are JSON strings or integers (VEC-8); a state is keyed
// by its JSON text, so the state "1" and the state 1 stay different.
"use strict";

const readline = require("readline");

const FAMILIES = { detours, rational_rules, prj, prj_episode };

class Rejected extends Error {
  constructor(clause, message) {
    super(`[${clause}] ${message}`);
    this.clause = clause;
  }
}

const key = (value) => JSON.stringify(value);

function atom(x, path) {
  if (typeof x === "string" || Number.isInteger(x)) return x;
  throw new Rejected("VEC-8", `${path}: a state or action must be a string or an integer`);
}

function rule(r, path) {
  if (!Array.isArray(r) || r.length !== 2) throw new Rejected("RULE-1", `${path}: a rule must be [state, action]`);
  return [atom(r[0], `${path}[0]`), atom(r[1], `${path}[1]`)];
}

function episodeOf(e, path) {
  if (!Array.isArray(e)) throw new Rejected("EPI-1", `${path}: an episode must be an array of rules`);
  if (e.length === 0) throw new Rejected("EPI-2", `${path}: an episode must not be empty`);
  return e.map((r, i) => rule(r, `${path}[${i}]`));
}

// A set of rules as a Map from key to rule.
function ruleSet(rules, path) {
  const out = new Map();
  (rules || []).forEach((r, i) => out.set(key(rule(r, `${path}[${i}]`)), r));
  return out;
}

// DET-1..DET-3: from the first state jump to its last position, take that
// rule, continue from the state that follows, until the last position.
function path(ep) {
  const last = new Map();
  ep.forEach(([s], i) => last.set(key(s), i));
  const positions = [last.get(key(ep[0][0]))];
  while (positions[positions.length - 1] !== ep.length - 1) {
    const next = ep[positions[positions.length - 1] + 1][0];
    positions.push(last.get(key(next)));
  }
  return positions;
}

// DET-4: the maximal runs of positions off the path, as [i, j).
function detours(input) {
  const ep = episodeOf(input.episode, "$.input.episode");
  const p = path(ep);
  const runs = [];
  let start = 0;
  for (const q of p) {
    if (q > start) runs.push([start, q]);
    start = q + 1;
  }
  return { path: p, detours: runs };
}

// RAT-1: the rules at the path's positions.
function rational_rules(input) {
  const ep = episodeOf(input.episode, "$.input.episode");
  const found = new Map();
  for (const q of path(ep)) found.set(key(ep[q]), ep[q]);
  return { rational: [...found.values()] };
}

// PEN-2, PEN-3: the states with a known rule, all of whose known rules are
// penalty rules or irrational.
function penaltyStates(known, penalty, irrational) {
  const safe = new Set();
  const seen = new Map();
  for (const [k, r] of known) {
    const s = key(r[0]);
    seen.set(s, r[0]);
    if (!penalty.has(k) && !irrational.has(k)) safe.add(s);
  }
  const out = new Map();
  for (const [s, state] of seen) if (!safe.has(s)) out.set(s, state);
  return out;
}

// PRJ-2: iterate PEN-1 and PEN-2 from no marks until nothing changes; the
// iteration is monotone, so it stops at the least fixpoint.
function prj(input) {
  const transitions = new Map(); // rule key -> array of successor keys
  const known = new Map();
  (input.transitions || []).forEach((pair, i) => {
    const r = rule(pair[0], `$.input.transitions[${i}][0]`);
    const k = key(r);
    if (transitions.has(k)) throw new Rejected("VEC-9", `$.input.transitions[${i}][0]: a rule appears twice`);
    transitions.set(k, pair[1].map((s, j) => key(atom(s, `$.input.transitions[${i}][1][${j}]`))));
    known.set(k, r);
  });
  const penalized = ruleSet(input.penalized, "$.input.penalized");
  const irrational = ruleSet(input.irrational, "$.input.irrational");
  for (const m of [penalized, irrational]) for (const [k, r] of m) known.set(k, r);
  let rules = new Map();
  for (;;) {
    const states = penaltyStates(known, rules, irrational);
    const next = new Map(penalized);
    for (const [k, r] of known) {
      if ((transitions.get(k) || []).some((s) => states.has(s))) next.set(k, r);
    }
    if (next.size === rules.size) {
      return { rules: [...rules.values()], states: [...penaltyStates(known, rules, irrational).values()] };
    }
    rules = next;
  }
}

// PRJE-1..PRJE-4: the last rule is judged; a rule of the episode is judged
// if the state that follows it somewhere in the episode is a penalty state,
// counting every known rule with its irrational and current penalty status.
function prj_episode(input) {
  const ep = episodeOf(input.episode, "$.input.episode");
  const known = ruleSet(input.known_rules, "$.input.known_rules");
  const prior = ruleSet(input.penalty_rules, "$.input.penalty_rules");
  const irrational = ruleSet(input.irrational, "$.input.irrational");
  for (const m of [prior, irrational]) for (const [k, r] of m) known.set(k, r);
  for (const r of ep) known.set(key(r), r);
  const last = ep[ep.length - 1];
  let judged = new Map([[key(last), last]]);
  for (;;) {
    const marked = new Map([...prior, ...judged]);
    const states = penaltyStates(known, marked, irrational);
    const next = new Map([[key(last), last]]);
    for (let i = 0; i + 1 < ep.length; i++) {
      if (states.has(key(ep[i + 1][0]))) next.set(key(ep[i]), ep[i]);
    }
    if (next.size === judged.size) return { judged: [...judged.values()] };
    judged = next;
  }
}

function answer(msg) {
  const seq = msg.seq;
  switch (msg.cmd) {
    case "start":
      return {
        version: 1,
        implementation: { name: "xol-js-example", language: "javascript", version: "1.0", homepage: "conformance/examples/xol_adapter.js" },
      };
    case "run": {
      const f = FAMILIES[msg.vector.family];
      if (!f || msg.vector.operation !== msg.vector.family) {
        return { seq, skipped: { reason: `the JavaScript example implements only ${Object.keys(FAMILIES).join(", ")}` } };
      }
      try {
        return { seq, result: f(msg.vector.input) };
      } catch (e) {
        if (e instanceof Rejected) return { seq, error: { message: e.message, clause: e.clause } };
        return { seq, error: { message: String(e) } };
      }
    }
    case "create":
    case "policy":
    case "take":
    case "end_episode":
      return { seq, skipped: { reason: "the JavaScript example implements no learner" } };
    default:
      return { seq: seq || 0, error: { message: `unknown command ${JSON.stringify(msg.cmd)}` } };
  }
}

const lines = readline.createInterface({ input: process.stdin });
lines.on("line", (line) => {
  if (!line.trim()) return;
  let msg;
  try {
    msg = JSON.parse(line);
  } catch (e) {
    process.stdout.write(JSON.stringify({ seq: 0, error: { message: `not JSON: ${e.message}` } }) + "\n");
    return;
  }
  if (msg.cmd === "stop") {
    lines.close();
    return;
  }
  process.stdout.write(JSON.stringify(answer(msg)) + "\n");
});
