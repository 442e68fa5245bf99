"""One module per family of claim kinds: each re-verifies a certificate from the scheme's own
definition and compares the derived value with the published one. A module registers its compare
functions itself (``@kind("name")``); ``registry()`` imports every module of the package, so a new
kind is one new function in one module, with no table elsewhere to keep in step."""
from __future__ import annotations

import functools
import hashlib
import importlib
import json
import pkgutil
from typing import Any, Callable

Compare = Callable[..., Any]  # (claim, scheme or {key: scheme}, certificate) -> Outcome
COMPARE: dict[str, Compare] = {}
#: kinds whose certificate names, per instance, other claims (by these keys, each key the kind of the
#: claim named) whose certificates the checker reads and passes on as ``referenced``
REFERENCES: dict[str, tuple[str, ...]] = {}


def kind(name: str, references: tuple[str, ...] = ()) -> Callable[[Compare], Compare]:
    """Register ``function`` as the check of claims of kind ``name``."""
    def register(function: Compare) -> Compare:
        if name in COMPARE:
            raise RuntimeError(f"claim kind {name!r} is registered twice")
        COMPARE[name] = function
        if references:
            REFERENCES[name] = references
        return function
    return register


_VERIFIED: dict[tuple, Any] = {}


def verified_once(verify: Callable[..., Any]) -> Callable[..., Any]:
    """``verify(scheme, certificate, *args)``, run once per process for each scheme (its whole
    definition) and certificate content (sha256 of its canonical JSON, without the ``claim`` field
    the envelope check has verified): a claim that builds on another's certificate (necessity,
    max_continuity, the method claims) or shares it (the claims of one table row) gets the facts
    verified in full the first time. The facts are shared: callers never mutate them."""
    @functools.wraps(verify)
    def once(scheme: Any, certificate: dict, *args: Any) -> Any:
        body = {k: v for k, v in certificate.items() if k != "claim"}
        digest = hashlib.sha256(json.dumps(body, sort_keys=True).encode()).hexdigest()
        key = (verify.__module__, verify.__qualname__, repr(scheme), digest, repr(args))
        if key not in _VERIFIED:
            _VERIFIED[key] = verify(scheme, certificate, *args)
        return _VERIFIED[key]
    return once


def registry() -> dict[str, Compare]:
    """Every registered kind (importing each module of the package registers its kinds)."""
    for module in pkgutil.iter_modules(__path__):
        importlib.import_module(f"{__name__}.{module.name}")
    return COMPARE
