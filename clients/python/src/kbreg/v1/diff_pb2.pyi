from kbreg.v1 import types_pb2 as _types_pb2
from google.protobuf.internal import containers as _containers
from google.protobuf import descriptor as _descriptor
from google.protobuf import message as _message
from collections.abc import Iterable as _Iterable, Mapping as _Mapping
from typing import ClassVar as _ClassVar, Optional as _Optional, Union as _Union

DESCRIPTOR: _descriptor.FileDescriptor

class DiffRequest(_message.Message):
    __slots__ = ("first", "second", "entity", "first_overlay", "second_overlay")
    FIRST_FIELD_NUMBER: _ClassVar[int]
    SECOND_FIELD_NUMBER: _ClassVar[int]
    ENTITY_FIELD_NUMBER: _ClassVar[int]
    FIRST_OVERLAY_FIELD_NUMBER: _ClassVar[int]
    SECOND_OVERLAY_FIELD_NUMBER: _ClassVar[int]
    first: str
    second: str
    entity: str
    first_overlay: _types_pb2.Overlay
    second_overlay: _types_pb2.Overlay
    def __init__(self, first: _Optional[str] = ..., second: _Optional[str] = ..., entity: _Optional[str] = ..., first_overlay: _Optional[_Union[_types_pb2.Overlay, _Mapping]] = ..., second_overlay: _Optional[_Union[_types_pb2.Overlay, _Mapping]] = ...) -> None: ...

class DiffResponse(_message.Message):
    __slots__ = ("first_version", "second_version", "only_in_first", "only_in_second")
    FIRST_VERSION_FIELD_NUMBER: _ClassVar[int]
    SECOND_VERSION_FIELD_NUMBER: _ClassVar[int]
    ONLY_IN_FIRST_FIELD_NUMBER: _ClassVar[int]
    ONLY_IN_SECOND_FIELD_NUMBER: _ClassVar[int]
    first_version: int
    second_version: int
    only_in_first: _containers.RepeatedCompositeFieldContainer[_types_pb2.Triple]
    only_in_second: _containers.RepeatedCompositeFieldContainer[_types_pb2.Triple]
    def __init__(self, first_version: _Optional[int] = ..., second_version: _Optional[int] = ..., only_in_first: _Optional[_Iterable[_Union[_types_pb2.Triple, _Mapping]]] = ..., only_in_second: _Optional[_Iterable[_Union[_types_pb2.Triple, _Mapping]]] = ...) -> None: ...
