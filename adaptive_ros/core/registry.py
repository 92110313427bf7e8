"""
Name -> class lookup for plants, structures and references.

A built-in is named by its short name (``van_der_pol``); a user's own class is
named ``package.module:ClassName`` and imported, so nothing in this package
has to be edited to add one.
"""

from __future__ import annotations

from dataclasses import dataclass
import importlib

from adaptive_ros.core.matrices import ConfigurationError


#: ROS parameter types of the Python ones a model parameter may have
ROS_TYPES = {float: 'double', int: 'integer', bool: 'bool', str: 'string'}


@dataclass(frozen=True)
class Parameter:
    """
    A named model parameter: default value and description (declared as a ROS parameter).

    A list parameter names its type, ``'double_array'`` or ``'string_array'``; its default is
    a list of that kind, or None (not set).
    """

    default: object
    description: str
    ros_type: str | None = None

    @property
    def kind(self) -> str:
        """Return the ROS parameter type: ``ros_type``, or the default's (double, integer, ...)."""
        return self.ros_type or ROS_TYPES[type(self.default)]


def resolve(kind: str, name: str, builtins: dict, base: type | None = None) -> type:
    """
    Return the class called ``name``: a key of ``builtins`` or ``module:Class``.

    A ``module:Class`` must name a subclass of ``base`` (the plant, structure or reference
    base class); anything else importable (``builtins:print``) is refused before it is called.
    """
    if name in builtins:
        return builtins[name]
    if ':' in name:
        module_name, _, attr = name.partition(':')
        try:
            found = getattr(importlib.import_module(module_name), attr)
        except (ImportError, AttributeError) as exc:
            raise ConfigurationError(kind, f"an importable 'module:Class' ({exc})", name) from None
        if base is not None and not (isinstance(found, type) and issubclass(found, base)):
            raise ConfigurationError(kind, f'a subclass of {base.__module__}.{base.__qualname__}',
                                     f'{name} ({type(found).__name__})')
        return found
    raise ConfigurationError(kind, f"one of {sorted(builtins)} or 'module:Class'", name)


def merge_parameters(kind: str, declared: dict, given: dict) -> dict:
    """Defaults of ``declared`` overridden by ``given``; unknown names are an error."""
    unknown = sorted(set(given) - set(declared))
    if unknown:
        raise ConfigurationError(f'{kind}.{unknown[0]}', f'one of {sorted(declared)}', unknown[0])
    out = {}
    for key, spec in declared.items():
        value = given.get(key, spec.default)
        if spec.kind.endswith('_array'):
            item = float if spec.kind == 'double_array' else str
            if value is not None and not (isinstance(value, (list, tuple)) and
                                          all(type(v) is item for v in value)):
                raise ConfigurationError(f'{kind}.{key}', f'a list of {item.__name__}s', value)
            out[key] = None if value is None else list(value)
            continue
        if type(value) is not type(spec.default):
            # The same rule as ROS parameters: 2 is not a double, write 2.0.
            raise ConfigurationError(f'{kind}.{key}', f'a {type(spec.default).__name__}',
                                     value)
        out[key] = value
    return out
