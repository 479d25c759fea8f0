// The conformance protocol: one request in, one reply out
// (spec/conformance.md §4: PROTO-1..PROTO-11).
//
// `Session.answer(request)` returns the reply object, or null for `stop`.
// Bad input is answered with an error naming the clause it breaks
// (PROTO-11); anything else that goes wrong is an error without a clause.
"use strict";

const { SpecError, show } = require("./errors");
const families = require("./families");
const { LEARNERS } = require("./learners");

// The protocol versions this adapter speaks (PROTO-2): 2, and 1 for
// `xol conform --protocol 1` (CONF-16).  Both have the same requests; 2
// requires the clause of every rejection (PROTO-11), which this adapter
// always names.  Under version 2 it speaks minor version 1 (PROTO-12): it
// offers the optional family `beyond` (penalty kinds and set_gamma,
// spec/beyond.md) and answers `set_gamma` (PROTO-13).
const VERSIONS = [1, 2];
const MINOR = 1;
const OPTIONAL_FAMILIES = ["beyond"];

const IMPLEMENTATION = {
  name: "xol-js",
  language: "javascript",
  version: "2.1",
  homepage: "conformance/examples/xol_adapter.js",
};

class Session {
  constructor() {
    this.agents = new Map(); // agent id -> learner
  }

  // PROTO-2: answer the handshake with the runner's version if spoken.
  start(request) {
    const version = VERSIONS.includes(request.version) ? request.version : VERSIONS[VERSIONS.length - 1];
    if (version === 1) return { version, implementation: IMPLEMENTATION };
    return { version, minor: MINOR, implementation: { ...IMPLEMENTATION, optional_families: OPTIONAL_FAMILIES } };
  }

  agent(id) {
    if (!this.agents.has(id)) throw new SpecError("PROTO-8", `no agent ${show(id)} was created`);
    return this.agents.get(id);
  }

  // The result of a request with a seq; throws on bad input.
  result(request) {
    switch (request.cmd) {
      case "run": {
        const vector = request.vector || {};
        return families.run(vector.family, vector.operation, vector.input); // PROTO-3
      }
      case "create": {
        const Learner = LEARNERS[request.learner];
        this.agents.delete(request.agent);
        this.agents.set(request.agent, new Learner(request.actions, request.config === undefined ? {} : request.config));
        return {};
      }
      case "policy":
        return { distribution: this.agent(request.agent).policy(request.observation) }; // PROTO-8, AG-2
      case "take":
        this.agent(request.agent).take(request.observation, request.action); // PROTO-9, AG-4
        return {};
      case "end_episode":
        this.agent(request.agent).endEpisode(request.outcome, request.kind); // AG-5, KIND-3
        return {};
      case "set_gamma": {
        const agent = this.agent(request.agent);
        if (typeof agent.setGamma !== "function") {
          throw new SpecError("PROTO-13", `${agent.constructor.name} has no gamma to set`); // PROTO-13
        }
        agent.setGamma(request.gamma); // PROTO-13, GAM-1
        return {};
      }
      default:
        throw new SpecError("PROTO-4", `unknown command ${show(request.cmd)}`);
    }
  }

  // Why a request asks for something this adapter does not have (a family,
  // an operation or a learner added to the suite later), or null.
  unknown(request) {
    if (request.cmd === "run" && request.vector && families.operation(request.vector.family, request.vector.operation) === null) {
      return `no operation ${show(request.vector.operation)} of family ${show(request.vector.family)} here`;
    }
    if (request.cmd === "create" && !Object.prototype.hasOwnProperty.call(LEARNERS, request.learner)) {
      return `no learner ${show(request.learner)} here (there are ${Object.keys(LEARNERS).join(", ")})`;
    }
    return null;
  }

  // PROTO-4, PROTO-5: exactly one reply, repeating the seq.
  answer(request) {
    if (request === null || typeof request !== "object" || Array.isArray(request)) {
      return { seq: 0, error: { message: `[PROTO-1] a request must be a JSON object, not ${show(request)}`, clause: "PROTO-1" } };
    }
    if (request.cmd === "start") return this.start(request);
    if (request.cmd === "stop") return null;
    const seq = Number.isSafeInteger(request.seq) && request.seq >= 0 ? request.seq : 0;
    const skip = this.unknown(request);
    if (skip !== null) return { seq, skipped: { reason: skip } };
    try {
      return { seq, result: this.result(request) };
    } catch (e) {
      if (e instanceof SpecError) return { seq, error: { message: e.message, clause: e.clause } };
      return { seq, error: { message: `internal error: ${e && e.stack ? e.stack.split("\n")[0] : String(e)}` } };
    }
  }
}

module.exports = { Session, VERSIONS, MINOR, OPTIONAL_FAMILIES, IMPLEMENTATION };
