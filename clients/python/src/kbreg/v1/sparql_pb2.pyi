from kbreg.v1 import types_pb2 as _types_pb2
from google.protobuf.internal import containers as _containers
from google.protobuf.internal import enum_type_wrapper as _enum_type_wrapper
from google.protobuf import descriptor as _descriptor
from google.protobuf import message as _message
from collections.abc import Iterable as _Iterable, Mapping as _Mapping
from typing import ClassVar as _ClassVar, Optional as _Optional, Union as _Union

DESCRIPTOR: _descriptor.FileDescriptor

class ResultFormat(int, metaclass=_enum_type_wrapper.EnumTypeWrapper):
    __slots__ = ()
    RESULT_FORMAT_UNSPECIFIED: _ClassVar[ResultFormat]
    RESULT_FORMAT_JSON: _ClassVar[ResultFormat]
    RESULT_FORMAT_XML: _ClassVar[ResultFormat]
    RESULT_FORMAT_CSV: _ClassVar[ResultFormat]
    RESULT_FORMAT_TSV: _ClassVar[ResultFormat]
    RESULT_FORMAT_TURTLE: _ClassVar[ResultFormat]
    RESULT_FORMAT_N_TRIPLES: _ClassVar[ResultFormat]
RESULT_FORMAT_UNSPECIFIED: ResultFormat
RESULT_FORMAT_JSON: ResultFormat
RESULT_FORMAT_XML: ResultFormat
RESULT_FORMAT_CSV: ResultFormat
RESULT_FORMAT_TSV: ResultFormat
RESULT_FORMAT_TURTLE: ResultFormat
RESULT_FORMAT_N_TRIPLES: ResultFormat

class QueryRequest(_message.Message):
    __slots__ = ("agent", "query", "overlay", "expected_version", "format")
    AGENT_FIELD_NUMBER: _ClassVar[int]
    QUERY_FIELD_NUMBER: _ClassVar[int]
    OVERLAY_FIELD_NUMBER: _ClassVar[int]
    EXPECTED_VERSION_FIELD_NUMBER: _ClassVar[int]
    FORMAT_FIELD_NUMBER: _ClassVar[int]
    agent: str
    query: str
    overlay: _types_pb2.Overlay
    expected_version: int
    format: ResultFormat
    def __init__(self, agent: _Optional[str] = ..., query: _Optional[str] = ..., overlay: _Optional[_Union[_types_pb2.Overlay, _Mapping]] = ..., expected_version: _Optional[int] = ..., format: _Optional[_Union[ResultFormat, str]] = ...) -> None: ...

class Term(_message.Message):
    __slots__ = ("iri", "blank_node", "literal", "name")
    IRI_FIELD_NUMBER: _ClassVar[int]
    BLANK_NODE_FIELD_NUMBER: _ClassVar[int]
    LITERAL_FIELD_NUMBER: _ClassVar[int]
    NAME_FIELD_NUMBER: _ClassVar[int]
    iri: str
    blank_node: str
    literal: _types_pb2.Literal
    name: str
    def __init__(self, iri: _Optional[str] = ..., blank_node: _Optional[str] = ..., literal: _Optional[_Union[_types_pb2.Literal, _Mapping]] = ..., name: _Optional[str] = ...) -> None: ...

class Row(_message.Message):
    __slots__ = ("values",)
    VALUES_FIELD_NUMBER: _ClassVar[int]
    values: _containers.RepeatedCompositeFieldContainer[Term]
    def __init__(self, values: _Optional[_Iterable[_Union[Term, _Mapping]]] = ...) -> None: ...

class Solutions(_message.Message):
    __slots__ = ("variables", "rows")
    VARIABLES_FIELD_NUMBER: _ClassVar[int]
    ROWS_FIELD_NUMBER: _ClassVar[int]
    variables: _containers.RepeatedScalarFieldContainer[str]
    rows: _containers.RepeatedCompositeFieldContainer[Row]
    def __init__(self, variables: _Optional[_Iterable[str]] = ..., rows: _Optional[_Iterable[_Union[Row, _Mapping]]] = ...) -> None: ...

class RdfTriple(_message.Message):
    __slots__ = ("subject", "predicate", "object")
    SUBJECT_FIELD_NUMBER: _ClassVar[int]
    PREDICATE_FIELD_NUMBER: _ClassVar[int]
    OBJECT_FIELD_NUMBER: _ClassVar[int]
    subject: Term
    predicate: Term
    object: Term
    def __init__(self, subject: _Optional[_Union[Term, _Mapping]] = ..., predicate: _Optional[_Union[Term, _Mapping]] = ..., object: _Optional[_Union[Term, _Mapping]] = ...) -> None: ...

class Graph(_message.Message):
    __slots__ = ("triples",)
    TRIPLES_FIELD_NUMBER: _ClassVar[int]
    triples: _containers.RepeatedCompositeFieldContainer[RdfTriple]
    def __init__(self, triples: _Optional[_Iterable[_Union[RdfTriple, _Mapping]]] = ...) -> None: ...

class QueryResponse(_message.Message):
    __slots__ = ("version", "solutions", "boolean", "graph", "serialized", "media_type")
    VERSION_FIELD_NUMBER: _ClassVar[int]
    SOLUTIONS_FIELD_NUMBER: _ClassVar[int]
    BOOLEAN_FIELD_NUMBER: _ClassVar[int]
    GRAPH_FIELD_NUMBER: _ClassVar[int]
    SERIALIZED_FIELD_NUMBER: _ClassVar[int]
    MEDIA_TYPE_FIELD_NUMBER: _ClassVar[int]
    version: int
    solutions: Solutions
    boolean: bool
    graph: Graph
    serialized: bytes
    media_type: str
    def __init__(self, version: _Optional[int] = ..., solutions: _Optional[_Union[Solutions, _Mapping]] = ..., boolean: _Optional[bool] = ..., graph: _Optional[_Union[Graph, _Mapping]] = ..., serialized: _Optional[bytes] = ..., media_type: _Optional[str] = ...) -> None: ...

class SparqlUpdateRequest(_message.Message):
    __slots__ = ("agent", "update")
    AGENT_FIELD_NUMBER: _ClassVar[int]
    UPDATE_FIELD_NUMBER: _ClassVar[int]
    agent: str
    update: str
    def __init__(self, agent: _Optional[str] = ..., update: _Optional[str] = ...) -> None: ...

class SparqlUpdateResponse(_message.Message):
    __slots__ = ("version",)
    VERSION_FIELD_NUMBER: _ClassVar[int]
    version: int
    def __init__(self, version: _Optional[int] = ...) -> None: ...
