from google.protobuf.internal import containers as _containers
from google.protobuf import descriptor as _descriptor
from google.protobuf import message as _message
from collections.abc import Iterable as _Iterable, Mapping as _Mapping
from typing import ClassVar as _ClassVar, Optional as _Optional, Union as _Union

DESCRIPTOR: _descriptor.FileDescriptor

class Document(_message.Message):
    __slots__ = ("name", "format", "content")
    NAME_FIELD_NUMBER: _ClassVar[int]
    FORMAT_FIELD_NUMBER: _ClassVar[int]
    CONTENT_FIELD_NUMBER: _ClassVar[int]
    name: str
    format: str
    content: str
    def __init__(self, name: _Optional[str] = ..., format: _Optional[str] = ..., content: _Optional[str] = ...) -> None: ...

class AgentInfo(_message.Message):
    __slots__ = ("name", "version", "asserted_facts", "visible_facts", "language", "profile", "habit_descriptions")
    NAME_FIELD_NUMBER: _ClassVar[int]
    VERSION_FIELD_NUMBER: _ClassVar[int]
    ASSERTED_FACTS_FIELD_NUMBER: _ClassVar[int]
    VISIBLE_FACTS_FIELD_NUMBER: _ClassVar[int]
    LANGUAGE_FIELD_NUMBER: _ClassVar[int]
    PROFILE_FIELD_NUMBER: _ClassVar[int]
    HABIT_DESCRIPTIONS_FIELD_NUMBER: _ClassVar[int]
    name: str
    version: int
    asserted_facts: int
    visible_facts: int
    language: str
    profile: str
    habit_descriptions: int
    def __init__(self, name: _Optional[str] = ..., version: _Optional[int] = ..., asserted_facts: _Optional[int] = ..., visible_facts: _Optional[int] = ..., language: _Optional[str] = ..., profile: _Optional[str] = ..., habit_descriptions: _Optional[int] = ...) -> None: ...

class Reasoning(_message.Message):
    __slots__ = ("profile", "used", "left_out", "inconsistencies")
    class UsedEntry(_message.Message):
        __slots__ = ("key", "value")
        KEY_FIELD_NUMBER: _ClassVar[int]
        VALUE_FIELD_NUMBER: _ClassVar[int]
        key: str
        value: int
        def __init__(self, key: _Optional[str] = ..., value: _Optional[int] = ...) -> None: ...
    class LeftOutEntry(_message.Message):
        __slots__ = ("key", "value")
        KEY_FIELD_NUMBER: _ClassVar[int]
        VALUE_FIELD_NUMBER: _ClassVar[int]
        key: str
        value: int
        def __init__(self, key: _Optional[str] = ..., value: _Optional[int] = ...) -> None: ...
    PROFILE_FIELD_NUMBER: _ClassVar[int]
    USED_FIELD_NUMBER: _ClassVar[int]
    LEFT_OUT_FIELD_NUMBER: _ClassVar[int]
    INCONSISTENCIES_FIELD_NUMBER: _ClassVar[int]
    profile: str
    used: _containers.ScalarMap[str, int]
    left_out: _containers.ScalarMap[str, int]
    inconsistencies: _containers.RepeatedCompositeFieldContainer[Inconsistency]
    def __init__(self, profile: _Optional[str] = ..., used: _Optional[_Mapping[str, int]] = ..., left_out: _Optional[_Mapping[str, int]] = ..., inconsistencies: _Optional[_Iterable[_Union[Inconsistency, _Mapping]]] = ...) -> None: ...

class Inconsistency(_message.Message):
    __slots__ = ("rule", "message")
    RULE_FIELD_NUMBER: _ClassVar[int]
    MESSAGE_FIELD_NUMBER: _ClassVar[int]
    rule: str
    message: str
    def __init__(self, rule: _Optional[str] = ..., message: _Optional[str] = ...) -> None: ...

class LoadSummary(_message.Message):
    __slots__ = ("sources", "statements", "ignored", "merged", "imports_followed", "imports_missing", "reasoning", "dialect", "dialect_reason", "merged_iris", "warnings")
    class IgnoredEntry(_message.Message):
        __slots__ = ("key", "value")
        KEY_FIELD_NUMBER: _ClassVar[int]
        VALUE_FIELD_NUMBER: _ClassVar[int]
        key: str
        value: int
        def __init__(self, key: _Optional[str] = ..., value: _Optional[int] = ...) -> None: ...
    class MergedEntry(_message.Message):
        __slots__ = ("key", "value")
        KEY_FIELD_NUMBER: _ClassVar[int]
        VALUE_FIELD_NUMBER: _ClassVar[int]
        key: str
        value: int
        def __init__(self, key: _Optional[str] = ..., value: _Optional[int] = ...) -> None: ...
    SOURCES_FIELD_NUMBER: _ClassVar[int]
    STATEMENTS_FIELD_NUMBER: _ClassVar[int]
    IGNORED_FIELD_NUMBER: _ClassVar[int]
    MERGED_FIELD_NUMBER: _ClassVar[int]
    IMPORTS_FOLLOWED_FIELD_NUMBER: _ClassVar[int]
    IMPORTS_MISSING_FIELD_NUMBER: _ClassVar[int]
    REASONING_FIELD_NUMBER: _ClassVar[int]
    DIALECT_FIELD_NUMBER: _ClassVar[int]
    DIALECT_REASON_FIELD_NUMBER: _ClassVar[int]
    MERGED_IRIS_FIELD_NUMBER: _ClassVar[int]
    WARNINGS_FIELD_NUMBER: _ClassVar[int]
    sources: _containers.RepeatedScalarFieldContainer[str]
    statements: int
    ignored: _containers.ScalarMap[str, int]
    merged: _containers.ScalarMap[str, int]
    imports_followed: _containers.RepeatedScalarFieldContainer[str]
    imports_missing: _containers.RepeatedScalarFieldContainer[str]
    reasoning: Reasoning
    dialect: str
    dialect_reason: str
    merged_iris: _containers.RepeatedScalarFieldContainer[str]
    warnings: _containers.RepeatedScalarFieldContainer[str]
    def __init__(self, sources: _Optional[_Iterable[str]] = ..., statements: _Optional[int] = ..., ignored: _Optional[_Mapping[str, int]] = ..., merged: _Optional[_Mapping[str, int]] = ..., imports_followed: _Optional[_Iterable[str]] = ..., imports_missing: _Optional[_Iterable[str]] = ..., reasoning: _Optional[_Union[Reasoning, _Mapping]] = ..., dialect: _Optional[str] = ..., dialect_reason: _Optional[str] = ..., merged_iris: _Optional[_Iterable[str]] = ..., warnings: _Optional[_Iterable[str]] = ...) -> None: ...

class CreateAgentRequest(_message.Message):
    __slots__ = ("name", "fork_of", "paths", "documents", "profile", "dialect")
    NAME_FIELD_NUMBER: _ClassVar[int]
    FORK_OF_FIELD_NUMBER: _ClassVar[int]
    PATHS_FIELD_NUMBER: _ClassVar[int]
    DOCUMENTS_FIELD_NUMBER: _ClassVar[int]
    PROFILE_FIELD_NUMBER: _ClassVar[int]
    DIALECT_FIELD_NUMBER: _ClassVar[int]
    name: str
    fork_of: str
    paths: _containers.RepeatedScalarFieldContainer[str]
    documents: _containers.RepeatedCompositeFieldContainer[Document]
    profile: str
    dialect: str
    def __init__(self, name: _Optional[str] = ..., fork_of: _Optional[str] = ..., paths: _Optional[_Iterable[str]] = ..., documents: _Optional[_Iterable[_Union[Document, _Mapping]]] = ..., profile: _Optional[str] = ..., dialect: _Optional[str] = ...) -> None: ...

class CreateAgentResponse(_message.Message):
    __slots__ = ("agent", "loaded")
    AGENT_FIELD_NUMBER: _ClassVar[int]
    LOADED_FIELD_NUMBER: _ClassVar[int]
    agent: AgentInfo
    loaded: LoadSummary
    def __init__(self, agent: _Optional[_Union[AgentInfo, _Mapping]] = ..., loaded: _Optional[_Union[LoadSummary, _Mapping]] = ...) -> None: ...

class DeleteAgentRequest(_message.Message):
    __slots__ = ("name",)
    NAME_FIELD_NUMBER: _ClassVar[int]
    name: str
    def __init__(self, name: _Optional[str] = ...) -> None: ...

class DeleteAgentResponse(_message.Message):
    __slots__ = ()
    def __init__(self) -> None: ...

class ListAgentsRequest(_message.Message):
    __slots__ = ()
    def __init__(self) -> None: ...

class ListAgentsResponse(_message.Message):
    __slots__ = ("agents",)
    AGENTS_FIELD_NUMBER: _ClassVar[int]
    agents: _containers.RepeatedCompositeFieldContainer[AgentInfo]
    def __init__(self, agents: _Optional[_Iterable[_Union[AgentInfo, _Mapping]]] = ...) -> None: ...

class GetAgentRequest(_message.Message):
    __slots__ = ("name",)
    NAME_FIELD_NUMBER: _ClassVar[int]
    name: str
    def __init__(self, name: _Optional[str] = ...) -> None: ...

class LoadRequest(_message.Message):
    __slots__ = ("agent", "paths", "documents", "dialect")
    AGENT_FIELD_NUMBER: _ClassVar[int]
    PATHS_FIELD_NUMBER: _ClassVar[int]
    DOCUMENTS_FIELD_NUMBER: _ClassVar[int]
    DIALECT_FIELD_NUMBER: _ClassVar[int]
    agent: str
    paths: _containers.RepeatedScalarFieldContainer[str]
    documents: _containers.RepeatedCompositeFieldContainer[Document]
    dialect: str
    def __init__(self, agent: _Optional[str] = ..., paths: _Optional[_Iterable[str]] = ..., documents: _Optional[_Iterable[_Union[Document, _Mapping]]] = ..., dialect: _Optional[str] = ...) -> None: ...

class LoadResponse(_message.Message):
    __slots__ = ("agent", "loaded")
    AGENT_FIELD_NUMBER: _ClassVar[int]
    LOADED_FIELD_NUMBER: _ClassVar[int]
    agent: AgentInfo
    loaded: LoadSummary
    def __init__(self, agent: _Optional[_Union[AgentInfo, _Mapping]] = ..., loaded: _Optional[_Union[LoadSummary, _Mapping]] = ...) -> None: ...

class SetProfileRequest(_message.Message):
    __slots__ = ("agent", "profile")
    AGENT_FIELD_NUMBER: _ClassVar[int]
    PROFILE_FIELD_NUMBER: _ClassVar[int]
    agent: str
    profile: str
    def __init__(self, agent: _Optional[str] = ..., profile: _Optional[str] = ...) -> None: ...

class SetProfileResponse(_message.Message):
    __slots__ = ("agent", "reasoning")
    AGENT_FIELD_NUMBER: _ClassVar[int]
    REASONING_FIELD_NUMBER: _ClassVar[int]
    agent: AgentInfo
    reasoning: Reasoning
    def __init__(self, agent: _Optional[_Union[AgentInfo, _Mapping]] = ..., reasoning: _Optional[_Union[Reasoning, _Mapping]] = ...) -> None: ...
