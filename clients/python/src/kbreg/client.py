"""A friendly layer over the kbreg.v1 gRPC API: plain Python values in, plain objects out.

    from kbreg import Client, replace

    with Client("127.0.0.1:50051") as kb:
        e = kb.refer("human_0", "C5", overlay=[replace("C2", "isInArea", ["area_white"])])
        print(e.success, e.cost, e.text)          # True 3.0 "the red cube with the digit 2"

Values: a `str` is an entity's local name; `int`, `float` and `bool` become typed literals;
`Literal(value, datatype, language)` is any other literal. Triples are `(subject, predicate,
object)` tuples. Overlays and updates are lists of changes made with `add`, `remove` and
`replace`, or a `{(subject, predicate): [values]}` dict of replace-values.

Errors are raised as `KbregError` subclasses named after the gRPC code (`NotFound`,
`InvalidArgument`, `FailedPrecondition`, `DeadlineExceeded`, `ResourceExhausted`...), whose
message names the bad field or entity.
"""

from __future__ import annotations

import os
import pathlib
from typing import Any, Iterable, Mapping, Optional, Union

import grpc

from kbreg.answers import (
    FORMATS,
    AgentInfo,
    Batch,
    Description,
    Diff,
    Expression,
    Fact,
    QueryResult,
    _agent,
    _batches,
    _expression,
    _from_term,
    _from_value,
)
from kbreg.errors import Unavailable, _error
from kbreg.v1 import (
    agents_pb2,
    agents_pb2_grpc,
    diff_pb2,
    diff_pb2_grpc,
    facts_pb2,
    facts_pb2_grpc,
    reg_pb2,
    reg_pb2_grpc,
    sparql_pb2,
    sparql_pb2_grpc,
)
from kbreg.values import Changes, TripleLike, _changes, _overlay, _triple

_OPTION_NAMES = (
    "usable",
    "unusable",
    "costs",
    "typing_cost",
    "soft_difference_cost",
    "complete",
    "language",
    "max_nodes",
    "lifted",
    "style",
)

_STYLES = {
    "optimal": reg_pb2.REG_STYLE_OPTIMAL,
    "human": reg_pb2.REG_STYLE_HUMAN,
    "adapted": reg_pb2.REG_STYLE_ADAPTED,
}


def reg_options(
    context: Optional[Iterable[TripleLike]] = None,
    symbols: Optional[Mapping[str, str]] = None,
    *,
    usable: Iterable[str] = (),
    unusable: Iterable[str] = (),
    costs: Optional[Mapping[str, float]] = None,
    typing_cost: Optional[float] = None,
    soft_difference_cost: Optional[float] = None,
    complete: bool = False,
    language: str = "",
    max_nodes: Optional[int] = None,
    lifted: bool = False,
    style: str = "optimal",
) -> reg_pb2.RegOptions:
    """REG options: context triples (`("?0", "isOnTopOf", "table_1")`), symbols
    (`{"?1": "cube_3"}`), usable and unusable property roots, property costs, the typing and
    soft-difference costs, completeness, the label language, a node budget, lifted properties,
    and the style (`"optimal"`, the cheapest; `"human"`, what people would say; `"adapted"`,
    what the agent would say, by the habits it learned: see `Client.learn`; the answer's cost
    is the hearer's either way)."""
    if style not in _STYLES:
        raise ValueError(f"unknown style {style!r}: use one of {sorted(_STYLES)}")
    o = reg_pb2.RegOptions(
        context=[_triple(t) for t in (context or [])],
        symbols=dict(symbols or {}),
        usable_properties=list(usable),
        unusable_properties=list(unusable),
        property_costs=dict(costs or {}),
        complete=complete,
        language=language,
        lifted=lifted,
        style=_STYLES[style],
    )
    if typing_cost is not None:
        o.typing_cost = typing_cost
    if soft_difference_cost is not None:
        o.soft_difference_cost = soft_difference_cost
    if max_nodes is not None:
        o.max_nodes = max_nodes
    return o


class Client:
    """A connection to a kbreg server. `timeout` (seconds) is the default deadline of a call;
    for a REG call the deadline also bounds the search (the answer then says
    `budget_exhausted`).

    `token` is sent with every call (`authorization: Bearer TOKEN`; default: `$KBREG_TOKEN`)
    for a server started with `--tokens`. `tls_ca` (a PEM file: the CA that signed the
    server's certificate, or the certificate itself) connects over TLS; `tls_server_name`
    overrides the name the certificate must carry (when `address` is an IP address the
    certificate does not name)."""

    def __init__(
        self,
        address: str = "127.0.0.1:50051",
        timeout: Optional[float] = 30.0,
        max_message_mib: int = 16,
        *,
        token: Optional[str] = None,
        tls_ca: Optional[Union[str, pathlib.Path]] = None,
        tls_server_name: Optional[str] = None,
    ):
        size = max_message_mib << 20
        self.address = address
        self.timeout = timeout
        token = token if token is not None else os.environ.get("KBREG_TOKEN") or None
        self._metadata = (("authorization", f"Bearer {token}"),) if token else None
        options = [("grpc.max_send_message_length", size), ("grpc.max_receive_message_length", size)]
        if tls_ca is not None:
            if tls_server_name:
                options.append(("grpc.ssl_target_name_override", tls_server_name))
            credentials = grpc.ssl_channel_credentials(root_certificates=pathlib.Path(tls_ca).read_bytes())
            self._channel = grpc.secure_channel(address, credentials, options=options)
        else:
            self._channel = grpc.insecure_channel(address, options=options)
        self._agents = agents_pb2_grpc.AgentsStub(self._channel)
        self._facts = facts_pb2_grpc.FactsStub(self._channel)
        self._sparql = sparql_pb2_grpc.SparqlStub(self._channel)
        self._diff = diff_pb2_grpc.BeliefDiffStub(self._channel)
        self._reg = reg_pb2_grpc.RegStub(self._channel)
        # the LoadSummary of the last create_agent or load (dialect, merges, missing imports…)
        self.last_load = None

    def close(self) -> None:
        """Closes the channel."""
        self._channel.close()

    def __enter__(self) -> "Client":
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    def _call(self, method, request, timeout: Optional[float] = None):
        try:
            return method(
                request, timeout=timeout if timeout is not None else self.timeout, metadata=self._metadata
            )
        except grpc.RpcError as e:
            raise _error(e) from None

    def wait_ready(self, timeout: float = 10.0) -> None:
        """Waits until the server accepts connections."""
        try:
            grpc.channel_ready_future(self._channel).result(timeout=timeout)
        except grpc.FutureTimeoutError:
            raise Unavailable("UNAVAILABLE", f"no kbreg server at {self.address} after {timeout} s") from None

    # -- agents

    def agents(self) -> list:
        """Every agent, sorted by name."""
        r = self._call(self._agents.ListAgents, agents_pb2.ListAgentsRequest())
        return [_agent(a) for a in r.agents]

    def agent(self, name: str) -> AgentInfo:
        """One agent."""
        return _agent(self._call(self._agents.GetAgent, agents_pb2.GetAgentRequest(name=name)))

    @staticmethod
    def _documents(files: Iterable, texts: Optional[Mapping[str, str]]) -> list:
        docs = [agents_pb2.Document(name=str(f), content=pathlib.Path(f).read_text(encoding="utf-8")) for f in files]
        docs += [agents_pb2.Document(name=n, content=t) for n, t in (texts or {}).items()]
        return docs

    def create_agent(
        self,
        name: str,
        *,
        fork_of: str = "",
        files: Iterable = (),
        texts: Optional[Mapping[str, str]] = None,
        server_paths: Iterable[str] = (),
        dialect: str = "",
    ) -> AgentInfo:
        """Creates an agent: empty, as a fork of another, or from ontology documents — local
        `files` (read here and sent), `texts` ({name: content}, the format from the name's
        extension) and `server_paths` (read by the server), read in `dialect`: "" or "auto" (the
        documents say), "standard" (a term is its IRI) or "ontologenius" (every name meets by
        its local name). What the load did is in `last_load`."""
        r = self._call(
            self._agents.CreateAgent,
            agents_pb2.CreateAgentRequest(
                name=name,
                fork_of=fork_of,
                paths=list(server_paths),
                documents=self._documents(files, texts),
                dialect=dialect,
            ),
        )
        self.last_load = r.loaded
        return _agent(r.agent)

    def load(
        self,
        agent: str,
        *,
        files: Iterable = (),
        texts: Optional[Mapping[str, str]] = None,
        server_paths: Iterable[str] = (),
        dialect: str = "",
    ) -> AgentInfo:
        """Loads more documents into an agent, as one batch (`dialect` as for `create_agent`);
        what the load did is in `last_load`."""
        r = self._call(
            self._agents.Load,
            agents_pb2.LoadRequest(
                agent=agent, paths=list(server_paths), documents=self._documents(files, texts), dialect=dialect
            ),
        )
        self.last_load = r.loaded
        return _agent(r.agent)

    def delete_agent(self, name: str) -> None:
        """Deletes an agent."""
        self._call(self._agents.DeleteAgent, agents_pb2.DeleteAgentRequest(name=name))

    # -- facts

    def update(self, agent: str, changes: Changes, expected_version: Optional[int] = None) -> int:
        """Applies one atomic batch; returns the new version. With `expected_version`, raises
        FailedPrecondition (nothing applied) if the agent changed meanwhile."""
        req = facts_pb2.UpdateRequest(agent=agent, changes=_changes(changes))
        if expected_version is not None:
            req.expected_version = expected_version
        return self._call(self._facts.Update, req).version

    def describe(self, agent: str, entity: str, overlay: Changes = None) -> Description:
        """Types, relations both ways and labels of an entity."""
        r = self._call(
            self._facts.Describe, facts_pb2.DescribeRequest(agent=agent, entity=entity, overlay=_overlay(overlay))
        )

        def facts(lines):
            return [Fact(f.subject, f.predicate, _from_value(f.object), f.asserted, f.direct) for f in lines]

        return Description(
            entity=r.entity,
            version=r.version,
            types={t.class_name: t.asserted for t in r.types},
            outgoing=facts(r.outgoing),
            incoming=facts(r.incoming),
            labels=[(l.text, l.language) for l in r.labels],
        )

    # -- SPARQL

    def query(self, agent: str, sparql: str, overlay: Changes = None, format: Optional[str] = None) -> QueryResult:
        """A SPARQL 1.1 query; `format` (json, xml, csv, tsv, ttl, nt) adds a W3C serialisation."""
        if format not in FORMATS:
            raise ValueError(f"unknown format {format!r}: use one of {sorted(f for f in FORMATS if f)}")
        r = self._call(
            self._sparql.Query,
            sparql_pb2.QueryRequest(agent=agent, query=sparql, overlay=_overlay(overlay), format=FORMATS[format]),
        )
        out = QueryResult(version=r.version, serialized=r.serialized, media_type=r.media_type)
        kind = r.WhichOneof("result")
        if kind == "solutions":
            out.variables = list(r.solutions.variables)
            out.rows = [
                {v: _from_term(t) for v, t in zip(out.variables, row.values) if t.WhichOneof("kind")}
                for row in r.solutions.rows
            ]
        elif kind == "boolean":
            out.boolean = r.boolean
        elif kind == "graph":
            out.triples = [(_from_term(t.subject), _from_term(t.predicate), _from_term(t.object)) for t in r.graph.triples]
        return out

    def sparql_update(self, agent: str, update: str) -> int:
        """A SPARQL 1.1 Update; returns the version afterwards."""
        return self._call(self._sparql.Update, sparql_pb2.SparqlUpdateRequest(agent=agent, update=update)).version

    # -- belief difference

    def diff(
        self, first: str, second: str, entity: str = "", first_overlay: Changes = None, second_overlay: Changes = None
    ) -> Diff:
        """Facts one agent holds and the other does not (types as `isA` triples)."""
        r = self._call(
            self._diff.Diff,
            diff_pb2.DiffRequest(
                first=first,
                second=second,
                entity=entity,
                first_overlay=_overlay(first_overlay),
                second_overlay=_overlay(second_overlay),
            ),
        )

        def triples(ts):
            return [(t.subject, t.predicate, _from_value(t.object)) for t in ts]

        return Diff(triples(r.only_in_first), triples(r.only_in_second), r.first_version, r.second_version)

    # -- REG

    def refer(
        self,
        agent: str,
        target: str,
        context: Optional[Iterable[TripleLike]] = None,
        symbols: Optional[Mapping[str, str]] = None,
        overlay: Changes = None,
        *,
        keep_cursor: bool = False,
        timeout: Optional[float] = None,
        **options,
    ) -> Expression:
        """The optimal referring expression for `target` in `agent`'s beliefs (on the
        hypothetical state `overlay`, when given). Options: see `reg_options`."""
        req = reg_pb2.ReferRequest(
            agent=agent,
            target=target,
            options=self._options(context, symbols, options),
            overlay=_overlay(overlay),
            keep_cursor=keep_cursor,
        )
        r = self._call(self._reg.Refer, req, timeout)
        return _expression(r.answer, r.version, r.cursor)

    def next(self, cursor: str, max_nodes: Optional[int] = None, timeout: Optional[float] = None) -> Expression:
        """The next-best expression of a `refer(..., keep_cursor=True)`."""
        req = reg_pb2.NextRequest(cursor=cursor)
        if max_nodes is not None:
            req.max_nodes = max_nodes
        r = self._call(self._reg.Next, req, timeout)
        return _expression(r.answer, r.version, r.cursor)

    def refer_batch(
        self,
        agent: str,
        targets: Iterable,
        context: Optional[Iterable[TripleLike]] = None,
        symbols: Optional[Mapping[str, str]] = None,
        overlay: Changes = None,
        *,
        timeout: Optional[float] = None,
        **options,
    ) -> Batch:
        """Several targets on one state (one communication). A target is a name (with the shared
        options) or a dict `{"target": ..., "context": ..., "symbols": ..., other options}`."""
        req = reg_pb2.ReferBatchRequest(
            agent=agent,
            targets=self._batch_targets(targets),
            defaults=self._options(context, symbols, options),
            overlay=_overlay(overlay),
        )
        r = self._call(self._reg.ReferBatch, req, timeout)
        return Batch([_expression(a, r.version) for a in r.answers], r.total_cost, r.all_succeeded, r.version)

    def refer_plan(
        self,
        agent: str,
        states: Iterable,
        context: Optional[Iterable[TripleLike]] = None,
        symbols: Optional[Mapping[str, str]] = None,
        *,
        brief: bool = False,
        timeout: Optional[float] = None,
        **options,
    ) -> list:
        """Many planned states in one call: `states` holds `(overlay, targets)` pairs, each
        overlay the changes on top of the agent (or None for the agent itself) and its targets
        as in `refer_batch`. One `Batch` per state, in order; every state is read on the same
        version of the agent. `brief` answers without the expressions (success, cost and
        distractors only), which is what a planner weighing states needs, and is faster."""
        defaults = self._options(context, symbols, options)
        r = self._call(self._reg.ReferPlan, self._plan_request(agent, states, defaults, brief), timeout)
        return _batches(r)

    def refer_stream(
        self,
        agent: str,
        plans: Iterable,
        context: Optional[Iterable[TripleLike]] = None,
        symbols: Optional[Mapping[str, str]] = None,
        *,
        brief: bool = False,
        timeout: Optional[float] = None,
        **options,
    ):
        """`refer_plan` as a stream, for a planner that produces its states as it goes: each
        element of `plans` (an iterable, possibly a generator) is a list of `(overlay, targets)`
        pairs sent as one message; yields, in order, the list of `Batch`es answering each. The
        server works on several messages at once. `timeout` bounds the whole stream (default: none;
        the server bounds each message by its call limit)."""
        defaults = self._options(context, symbols, options)  # checked now, not in gRPC's thread
        requests = (self._plan_request(agent, states, defaults, brief) for states in plans)
        try:
            for r in self._reg.ReferStream(requests, timeout=timeout, metadata=self._metadata):
                yield _batches(r)
        except grpc.RpcError as e:
            raise _error(e) from None

    def _plan_request(self, agent, states, defaults, brief) -> reg_pb2.ReferPlanRequest:
        return reg_pb2.ReferPlanRequest(
            agent=agent,
            states=[
                reg_pb2.PlanState(overlay=_overlay(overlay), targets=self._batch_targets(targets))
                for overlay, targets in states
            ],
            defaults=defaults,
            brief=brief,
        )

    def _batch_targets(self, targets: Iterable) -> list:
        batch = []
        for t in targets:
            if isinstance(t, str):
                batch.append(reg_pb2.BatchTarget(target=t))
            else:
                t = dict(t)
                name = t.pop("target")
                own = self._options(t.pop("context", None), t.pop("symbols", None), t)
                batch.append(reg_pb2.BatchTarget(target=name, options=own))
        return batch

    def rank(
        self,
        agent: str,
        candidates: Iterable[str],
        context: Optional[Iterable[TripleLike]] = None,
        symbols: Optional[Mapping[str, str]] = None,
        overlay: Changes = None,
        *,
        timeout: Optional[float] = None,
        **options,
    ) -> list:
        """Candidates by the cost of referring to them, best first."""
        req = reg_pb2.RankRequest(
            agent=agent,
            candidates=list(candidates),
            options=self._options(context, symbols, options),
            overlay=_overlay(overlay),
        )
        r = self._call(self._reg.Rank, req, timeout)
        return [_expression(a, r.version) for a in r.answers]

    # -- understanding (see kbreg.receiver)

    def interpret(self, agent: str, text: Optional[str] = None, **kwargs):
        """Interprets a description in the speaker `agent`'s beliefs: a `kbreg.receiver`
        Interpretation (resolved, ambiguous with its question, or nothing)."""
        from kbreg.receiver import interpret

        return interpret(self, agent, text, **kwargs)

    def reply(self, agent: str, context, answer, **kwargs):
        """Interprets the reply to an interpretation's question (`context`: that interpretation,
        or its context); `answer` is words or `kbreg.Pointing(entity)`."""
        from kbreg.receiver import reply

        return reply(self, agent, context, answer, **kwargs)

    def learn(
        self,
        agent: str,
        descriptions: Iterable = (),
        *,
        forget: bool = False,
        expected_version: Optional[int] = None,
        language: str = "",
        timeout: Optional[float] = None,
    ) -> tuple:
        """Teaches the speaker `agent`'s habits descriptions it gave, in one write: each a
        `(target, text)` pair (`("b1", "the ball")`) or `(target, triples, bindings)` with
        triples as REG returns them (`[("?0", "isA", "Ball")]`). `forget=True` forgets what was
        learned before. The adapted style (`style="adapted"`) then speaks like the agent.
        Returns (the agent's version, the descriptions learned so far)."""
        from kbreg.v1 import interpret_pb2, interpret_pb2_grpc

        heard = []
        for d in descriptions:
            if len(d) == 2 and isinstance(d[1], str):
                heard.append(interpret_pb2.HeardDescription(target=d[0], text=d[1]))
            else:
                target, triples, bindings = d
                heard.append(
                    interpret_pb2.HeardDescription(
                        target=target,
                        triples=interpret_pb2.DescriptionTriples(triples=[_triple(t) for t in triples]),
                        bindings=dict(bindings or {}),
                    )
                )
        req = interpret_pb2.LearnRequest(
            agent=agent, descriptions=heard, forget=forget, language=language
        )
        if expected_version is not None:
            req.expected_version = expected_version
        stub = interpret_pb2_grpc.InterpretStub(self._channel)
        r = self._call(stub.Learn, req, timeout)
        return r.version, r.descriptions

    @staticmethod
    def _options(context, symbols, options: Mapping[str, Any]) -> reg_pb2.RegOptions:
        unknown = set(options) - set(_OPTION_NAMES)
        if unknown:
            raise TypeError(f"unknown REG option(s) {sorted(unknown)}: use {list(_OPTION_NAMES)}")
        return reg_options(context, symbols, **options)
