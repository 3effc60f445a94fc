from kbreg.v1 import types_pb2 as _types_pb2
from google.protobuf.internal import containers as _containers
from google.protobuf import descriptor as _descriptor
from google.protobuf import message as _message
from collections.abc import Iterable as _Iterable, Mapping as _Mapping
from typing import ClassVar as _ClassVar, Optional as _Optional, Union as _Union

DESCRIPTOR: _descriptor.FileDescriptor

class UpdateRequest(_message.Message):
    __slots__ = ("agent", "changes", "expected_version")
    AGENT_FIELD_NUMBER: _ClassVar[int]
    CHANGES_FIELD_NUMBER: _ClassVar[int]
    EXPECTED_VERSION_FIELD_NUMBER: _ClassVar[int]
    agent: str
    changes: _containers.RepeatedCompositeFieldContainer[_types_pb2.Change]
    expected_version: int
    def __init__(self, agent: _Optional[str] = ..., changes: _Optional[_Iterable[_Union[_types_pb2.Change, _Mapping]]] = ..., expected_version: _Optional[int] = ...) -> None: ...

class UpdateResponse(_message.Message):
    __slots__ = ("version",)
    VERSION_FIELD_NUMBER: _ClassVar[int]
    version: int
    def __init__(self, version: _Optional[int] = ...) -> None: ...

class DescribeRequest(_message.Message):
    __slots__ = ("agent", "entity", "overlay", "expected_version")
    AGENT_FIELD_NUMBER: _ClassVar[int]
    ENTITY_FIELD_NUMBER: _ClassVar[int]
    OVERLAY_FIELD_NUMBER: _ClassVar[int]
    EXPECTED_VERSION_FIELD_NUMBER: _ClassVar[int]
    agent: str
    entity: str
    overlay: _types_pb2.Overlay
    expected_version: int
    def __init__(self, agent: _Optional[str] = ..., entity: _Optional[str] = ..., overlay: _Optional[_Union[_types_pb2.Overlay, _Mapping]] = ..., expected_version: _Optional[int] = ...) -> None: ...

class TypeFact(_message.Message):
    __slots__ = ("class_name", "asserted", "why")
    CLASS_NAME_FIELD_NUMBER: _ClassVar[int]
    ASSERTED_FIELD_NUMBER: _ClassVar[int]
    WHY_FIELD_NUMBER: _ClassVar[int]
    class_name: str
    asserted: bool
    why: str
    def __init__(self, class_name: _Optional[str] = ..., asserted: _Optional[bool] = ..., why: _Optional[str] = ...) -> None: ...

class RelationFact(_message.Message):
    __slots__ = ("subject", "predicate", "object", "asserted", "direct", "why")
    SUBJECT_FIELD_NUMBER: _ClassVar[int]
    PREDICATE_FIELD_NUMBER: _ClassVar[int]
    OBJECT_FIELD_NUMBER: _ClassVar[int]
    ASSERTED_FIELD_NUMBER: _ClassVar[int]
    DIRECT_FIELD_NUMBER: _ClassVar[int]
    WHY_FIELD_NUMBER: _ClassVar[int]
    subject: str
    predicate: str
    object: _types_pb2.Value
    asserted: bool
    direct: bool
    why: str
    def __init__(self, subject: _Optional[str] = ..., predicate: _Optional[str] = ..., object: _Optional[_Union[_types_pb2.Value, _Mapping]] = ..., asserted: _Optional[bool] = ..., direct: _Optional[bool] = ..., why: _Optional[str] = ...) -> None: ...

class Label(_message.Message):
    __slots__ = ("text", "language")
    TEXT_FIELD_NUMBER: _ClassVar[int]
    LANGUAGE_FIELD_NUMBER: _ClassVar[int]
    text: str
    language: str
    def __init__(self, text: _Optional[str] = ..., language: _Optional[str] = ...) -> None: ...

class DescribeResponse(_message.Message):
    __slots__ = ("version", "entity", "types", "outgoing", "incoming", "labels")
    VERSION_FIELD_NUMBER: _ClassVar[int]
    ENTITY_FIELD_NUMBER: _ClassVar[int]
    TYPES_FIELD_NUMBER: _ClassVar[int]
    OUTGOING_FIELD_NUMBER: _ClassVar[int]
    INCOMING_FIELD_NUMBER: _ClassVar[int]
    LABELS_FIELD_NUMBER: _ClassVar[int]
    version: int
    entity: str
    types: _containers.RepeatedCompositeFieldContainer[TypeFact]
    outgoing: _containers.RepeatedCompositeFieldContainer[RelationFact]
    incoming: _containers.RepeatedCompositeFieldContainer[RelationFact]
    labels: _containers.RepeatedCompositeFieldContainer[Label]
    def __init__(self, version: _Optional[int] = ..., entity: _Optional[str] = ..., types: _Optional[_Iterable[_Union[TypeFact, _Mapping]]] = ..., outgoing: _Optional[_Iterable[_Union[RelationFact, _Mapping]]] = ..., incoming: _Optional[_Iterable[_Union[RelationFact, _Mapping]]] = ..., labels: _Optional[_Iterable[_Union[Label, _Mapping]]] = ...) -> None: ...
