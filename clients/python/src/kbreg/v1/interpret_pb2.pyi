from kbreg.v1 import reg_pb2 as _reg_pb2
from kbreg.v1 import types_pb2 as _types_pb2
from google.protobuf.internal import containers as _containers
from google.protobuf.internal import enum_type_wrapper as _enum_type_wrapper
from google.protobuf import descriptor as _descriptor
from google.protobuf import message as _message
from collections.abc import Iterable as _Iterable, Mapping as _Mapping
from typing import ClassVar as _ClassVar, Optional as _Optional, Union as _Union

DESCRIPTOR: _descriptor.FileDescriptor

class Outcome(int, metaclass=_enum_type_wrapper.EnumTypeWrapper):
    __slots__ = ()
    OUTCOME_UNSPECIFIED: _ClassVar[Outcome]
    OUTCOME_RESOLVED: _ClassVar[Outcome]
    OUTCOME_AMBIGUOUS: _ClassVar[Outcome]
    OUTCOME_NOTHING: _ClassVar[Outcome]
OUTCOME_UNSPECIFIED: Outcome
OUTCOME_RESOLVED: Outcome
OUTCOME_AMBIGUOUS: Outcome
OUTCOME_NOTHING: Outcome

class DescriptionTriples(_message.Message):
    __slots__ = ("triples",)
    TRIPLES_FIELD_NUMBER: _ClassVar[int]
    triples: _containers.RepeatedCompositeFieldContainer[_types_pb2.Triple]
    def __init__(self, triples: _Optional[_Iterable[_Union[_types_pb2.Triple, _Mapping]]] = ...) -> None: ...

class ClarifyOptions(_message.Message):
    __slots__ = ("reg", "max_alternatives")
    REG_FIELD_NUMBER: _ClassVar[int]
    MAX_ALTERNATIVES_FIELD_NUMBER: _ClassVar[int]
    reg: _reg_pb2.RegOptions
    max_alternatives: int
    def __init__(self, reg: _Optional[_Union[_reg_pb2.RegOptions, _Mapping]] = ..., max_alternatives: _Optional[int] = ...) -> None: ...

class InterpretRequest(_message.Message):
    __slots__ = ("agent", "text", "triples", "language", "clarify", "overlay", "expected_version", "hearer", "learn")
    AGENT_FIELD_NUMBER: _ClassVar[int]
    TEXT_FIELD_NUMBER: _ClassVar[int]
    TRIPLES_FIELD_NUMBER: _ClassVar[int]
    LANGUAGE_FIELD_NUMBER: _ClassVar[int]
    CLARIFY_FIELD_NUMBER: _ClassVar[int]
    OVERLAY_FIELD_NUMBER: _ClassVar[int]
    EXPECTED_VERSION_FIELD_NUMBER: _ClassVar[int]
    HEARER_FIELD_NUMBER: _ClassVar[int]
    LEARN_FIELD_NUMBER: _ClassVar[int]
    agent: str
    text: str
    triples: DescriptionTriples
    language: str
    clarify: ClarifyOptions
    overlay: _types_pb2.Overlay
    expected_version: int
    hearer: str
    learn: bool
    def __init__(self, agent: _Optional[str] = ..., text: _Optional[str] = ..., triples: _Optional[_Union[DescriptionTriples, _Mapping]] = ..., language: _Optional[str] = ..., clarify: _Optional[_Union[ClarifyOptions, _Mapping]] = ..., overlay: _Optional[_Union[_types_pb2.Overlay, _Mapping]] = ..., expected_version: _Optional[int] = ..., hearer: _Optional[str] = ..., learn: _Optional[bool] = ...) -> None: ...

class DialogueContext(_message.Message):
    __slots__ = ("triples", "candidates", "turn")
    TRIPLES_FIELD_NUMBER: _ClassVar[int]
    CANDIDATES_FIELD_NUMBER: _ClassVar[int]
    TURN_FIELD_NUMBER: _ClassVar[int]
    triples: _containers.RepeatedCompositeFieldContainer[_types_pb2.Triple]
    candidates: _containers.RepeatedScalarFieldContainer[str]
    turn: int
    def __init__(self, triples: _Optional[_Iterable[_Union[_types_pb2.Triple, _Mapping]]] = ..., candidates: _Optional[_Iterable[str]] = ..., turn: _Optional[int] = ...) -> None: ...

class ReplyRequest(_message.Message):
    __slots__ = ("agent", "context", "text", "entity", "language", "clarify", "overlay", "expected_version", "hearer")
    AGENT_FIELD_NUMBER: _ClassVar[int]
    CONTEXT_FIELD_NUMBER: _ClassVar[int]
    TEXT_FIELD_NUMBER: _ClassVar[int]
    ENTITY_FIELD_NUMBER: _ClassVar[int]
    LANGUAGE_FIELD_NUMBER: _ClassVar[int]
    CLARIFY_FIELD_NUMBER: _ClassVar[int]
    OVERLAY_FIELD_NUMBER: _ClassVar[int]
    EXPECTED_VERSION_FIELD_NUMBER: _ClassVar[int]
    HEARER_FIELD_NUMBER: _ClassVar[int]
    agent: str
    context: DialogueContext
    text: str
    entity: str
    language: str
    clarify: ClarifyOptions
    overlay: _types_pb2.Overlay
    expected_version: int
    hearer: str
    def __init__(self, agent: _Optional[str] = ..., context: _Optional[_Union[DialogueContext, _Mapping]] = ..., text: _Optional[str] = ..., entity: _Optional[str] = ..., language: _Optional[str] = ..., clarify: _Optional[_Union[ClarifyOptions, _Mapping]] = ..., overlay: _Optional[_Union[_types_pb2.Overlay, _Mapping]] = ..., expected_version: _Optional[int] = ..., hearer: _Optional[str] = ...) -> None: ...

class Candidate(_message.Message):
    __slots__ = ("entity", "bindings", "expression")
    class BindingsEntry(_message.Message):
        __slots__ = ("key", "value")
        KEY_FIELD_NUMBER: _ClassVar[int]
        VALUE_FIELD_NUMBER: _ClassVar[int]
        key: str
        value: str
        def __init__(self, key: _Optional[str] = ..., value: _Optional[str] = ...) -> None: ...
    ENTITY_FIELD_NUMBER: _ClassVar[int]
    BINDINGS_FIELD_NUMBER: _ClassVar[int]
    EXPRESSION_FIELD_NUMBER: _ClassVar[int]
    entity: str
    bindings: _containers.ScalarMap[str, str]
    expression: _reg_pb2.RegAnswer
    def __init__(self, entity: _Optional[str] = ..., bindings: _Optional[_Mapping[str, str]] = ..., expression: _Optional[_Union[_reg_pb2.RegAnswer, _Mapping]] = ...) -> None: ...

class UnreadWord(_message.Message):
    __slots__ = ("word", "offset", "unknown")
    WORD_FIELD_NUMBER: _ClassVar[int]
    OFFSET_FIELD_NUMBER: _ClassVar[int]
    UNKNOWN_FIELD_NUMBER: _ClassVar[int]
    word: str
    offset: int
    unknown: bool
    def __init__(self, word: _Optional[str] = ..., offset: _Optional[int] = ..., unknown: _Optional[bool] = ...) -> None: ...

class InterpretResponse(_message.Message):
    __slots__ = ("version", "outcome", "candidates", "question", "understood", "indefinite", "unread", "unmatched", "closest", "context", "message", "learned_version")
    VERSION_FIELD_NUMBER: _ClassVar[int]
    OUTCOME_FIELD_NUMBER: _ClassVar[int]
    CANDIDATES_FIELD_NUMBER: _ClassVar[int]
    QUESTION_FIELD_NUMBER: _ClassVar[int]
    UNDERSTOOD_FIELD_NUMBER: _ClassVar[int]
    INDEFINITE_FIELD_NUMBER: _ClassVar[int]
    UNREAD_FIELD_NUMBER: _ClassVar[int]
    UNMATCHED_FIELD_NUMBER: _ClassVar[int]
    CLOSEST_FIELD_NUMBER: _ClassVar[int]
    CONTEXT_FIELD_NUMBER: _ClassVar[int]
    MESSAGE_FIELD_NUMBER: _ClassVar[int]
    LEARNED_VERSION_FIELD_NUMBER: _ClassVar[int]
    version: int
    outcome: Outcome
    candidates: _containers.RepeatedCompositeFieldContainer[Candidate]
    question: str
    understood: _containers.RepeatedCompositeFieldContainer[_types_pb2.Triple]
    indefinite: bool
    unread: _containers.RepeatedCompositeFieldContainer[UnreadWord]
    unmatched: _containers.RepeatedScalarFieldContainer[str]
    closest: _containers.RepeatedScalarFieldContainer[str]
    context: DialogueContext
    message: str
    learned_version: int
    def __init__(self, version: _Optional[int] = ..., outcome: _Optional[_Union[Outcome, str]] = ..., candidates: _Optional[_Iterable[_Union[Candidate, _Mapping]]] = ..., question: _Optional[str] = ..., understood: _Optional[_Iterable[_Union[_types_pb2.Triple, _Mapping]]] = ..., indefinite: _Optional[bool] = ..., unread: _Optional[_Iterable[_Union[UnreadWord, _Mapping]]] = ..., unmatched: _Optional[_Iterable[str]] = ..., closest: _Optional[_Iterable[str]] = ..., context: _Optional[_Union[DialogueContext, _Mapping]] = ..., message: _Optional[str] = ..., learned_version: _Optional[int] = ...) -> None: ...

class HeardDescription(_message.Message):
    __slots__ = ("target", "text", "triples", "bindings")
    class BindingsEntry(_message.Message):
        __slots__ = ("key", "value")
        KEY_FIELD_NUMBER: _ClassVar[int]
        VALUE_FIELD_NUMBER: _ClassVar[int]
        key: str
        value: str
        def __init__(self, key: _Optional[str] = ..., value: _Optional[str] = ...) -> None: ...
    TARGET_FIELD_NUMBER: _ClassVar[int]
    TEXT_FIELD_NUMBER: _ClassVar[int]
    TRIPLES_FIELD_NUMBER: _ClassVar[int]
    BINDINGS_FIELD_NUMBER: _ClassVar[int]
    target: str
    text: str
    triples: DescriptionTriples
    bindings: _containers.ScalarMap[str, str]
    def __init__(self, target: _Optional[str] = ..., text: _Optional[str] = ..., triples: _Optional[_Union[DescriptionTriples, _Mapping]] = ..., bindings: _Optional[_Mapping[str, str]] = ...) -> None: ...

class LearnRequest(_message.Message):
    __slots__ = ("agent", "descriptions", "forget", "expected_version", "language")
    AGENT_FIELD_NUMBER: _ClassVar[int]
    DESCRIPTIONS_FIELD_NUMBER: _ClassVar[int]
    FORGET_FIELD_NUMBER: _ClassVar[int]
    EXPECTED_VERSION_FIELD_NUMBER: _ClassVar[int]
    LANGUAGE_FIELD_NUMBER: _ClassVar[int]
    agent: str
    descriptions: _containers.RepeatedCompositeFieldContainer[HeardDescription]
    forget: bool
    expected_version: int
    language: str
    def __init__(self, agent: _Optional[str] = ..., descriptions: _Optional[_Iterable[_Union[HeardDescription, _Mapping]]] = ..., forget: _Optional[bool] = ..., expected_version: _Optional[int] = ..., language: _Optional[str] = ...) -> None: ...

class LearnResponse(_message.Message):
    __slots__ = ("version", "descriptions")
    VERSION_FIELD_NUMBER: _ClassVar[int]
    DESCRIPTIONS_FIELD_NUMBER: _ClassVar[int]
    version: int
    descriptions: int
    def __init__(self, version: _Optional[int] = ..., descriptions: _Optional[int] = ...) -> None: ...
