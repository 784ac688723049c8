"""Problems from a config file or a Python dict: check and solve them.

A problem is what ``belay check`` and ``belay solve`` work on: the config is read with its base
overlays and overrides, validated against the same schemas (the plugins' own for their options)
and built into the plugins' objects. Every mistake raises :class:`belay.ConfigError` with the
message the command line prints, which names the file (or "<dict>"), line and key path.
"""

from __future__ import annotations

import json
import math
import os
from pathlib import Path
from typing import Any, Callable, Dict, Iterable, Mapping, Optional, Sequence, Union

from . import _belay
from .errors import InvalidInput
from .result import Result

Overrides = Union[None, str, Mapping[str, Any], Sequence[str]]


def _flow(value: Any) -> str:
    """A Python value as YAML flow text (what ``--set key=<text>`` takes)."""
    if value is None:
        return "null"
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        if math.isnan(value):
            return ".nan"
        if math.isinf(value):
            return ".inf" if value > 0 else "-.inf"
        return repr(value)
    if isinstance(value, str):
        return json.dumps(value)  # a double-quoted YAML string
    if isinstance(value, Mapping):
        return "{" + ", ".join(f"{json.dumps(str(k))}: {_flow(v)}" for k, v in value.items()) + "}"
    if hasattr(value, "tolist"):  # numpy arrays and scalars
        return _flow(value.tolist())
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(_flow(v) for v in value) + "]"
    raise InvalidInput(
        f"set: a value of Python type '{type(value).__name__}': give None, a bool, int, float, "
        "str, list or dict"
    )


def overrides(set: Overrides) -> list:
    """``--set`` assignments from ``set``: a "key.path=value" string, a list of them, or a dict
    {"key.path": value}. Dict values that are strings are YAML text, as after ``--set key=``
    ("ipopt", "[1, 2]"); other values are converted (None resets the key to its default)."""
    if set is None:
        return []
    if isinstance(set, str):
        return [set]
    if isinstance(set, Mapping):
        out = []
        for k, v in set.items():
            if v is None:
                out.append(f"{k}=")
            elif isinstance(v, str):
                out.append(f"{k}={v}")
            else:
                out.append(f"{k}={_flow(v)}")
        return out
    items = list(set)
    for i, a in enumerate(items):
        if not isinstance(a, str):
            raise InvalidInput(f"set[{i}]: {a!r} is not a 'key.path=value' string")
    return items


def _dirs(plugin_dirs: Iterable) -> list:
    return [os.fspath(d) for d in plugin_dirs]


class Problem:
    """A problem built from a config: :func:`belay.load` or :meth:`Problem.from_dict`.

    The NLP is transcribed once, at the first :meth:`check` or :meth:`solve`; solves of one
    problem run one after the other (from any thread), each with the GIL released.
    """

    def __init__(self, impl):
        self._impl = impl

    @classmethod
    def from_dict(
        cls,
        document: Mapping[str, Any],
        set: Overrides = None,
        directory=None,
        origin: str = "<dict>",
        plugin_dirs: Iterable = (),
    ) -> "Problem":
        """A problem from a dict with the schema of a config file (model, horizon, terms, ...).

        A "base" entry (a file name or a list of them, relative to ``directory``, default the
        current one) names YAML overlays merged in order under the dict, as in a file. Errors
        name ``origin`` where a file would be named: "<dict>: horizon.intervalz: unknown key".
        """
        if not isinstance(document, Mapping):
            raise InvalidInput(
                f"from_dict: a problem is a dict (model, horizon, terms, ...), "
                f"not {type(document).__name__}"
            )
        doc = dict(document)
        base = doc.pop("base", None)
        bases = [] if base is None else [base] if isinstance(base, (str, os.PathLike)) else list(base)
        here = Path(directory) if directory is not None else Path.cwd()
        resolved = [os.fspath(here / b) for b in bases]
        return cls(_belay.Problem.from_object(doc, origin, resolved, overrides(set), _dirs(plugin_dirs)))

    @property
    def file(self) -> Optional[str]:
        """The config file, or None for a problem from a dict."""
        return self._impl.file() or None

    @property
    def config(self) -> Dict[str, Any]:
        """The resolved config (bases merged, overrides applied) as a dict."""
        return json.loads(self._impl.config_json())

    @property
    def config_yaml(self) -> str:
        """The resolved config as YAML text (the order of its keys kept)."""
        return self._impl.config_yaml()

    def check(self) -> Dict[str, Any]:
        """``belay check --json``: variables, constraints (equalities, inequalities), Jacobian and
        Hessian nonzeros, the stage structure, rows and cost terms per term family
        ("families"), and the NLP's fingerprint."""
        return json.loads(self._impl.check())

    def solve(
        self,
        warm_start: Union[None, Result, str, os.PathLike] = None,
        warm_duals: bool = False,
        solver: Optional[str] = None,
        options: Optional[Mapping[str, Any]] = None,
        time_limit: float = 0,
        callback: Optional[Callable[[int, float, float, float], Optional[bool]]] = None,
        threads: int = 1,
        jit: bool = False,
    ) -> Result:
        """``belay solve``: returns the :class:`Result`, converged or not (see its ``status``).

        - ``warm_start``: a Result or a result.json path of the same model, horizon and schedule
          (its decision vector; with ``warm_duals`` also its multipliers);
        - ``solver``: an NLP solver plugin instead of the config's; ``options``: its options
          (merged over the config's when the plugin is the config's);
        - ``time_limit``: s of wall time, then the solve stops with status "time_limit";
        - ``callback(iteration, objective, inf_pr, inf_du)``: called once per iteration (with the
          GIL); returning False stops the solve, an exception stops it and is raised here;
        - ``threads``: the evaluations on that many threads (1 .. 64; ``belay solve --threads``);
        - ``jit``: the NLP's functions compiled to native code first (``belay solve --jit``:
          the system C compiler, objects cached under $BELAY_JIT_CACHE or ~/.cache/belay/jit;
          the same results to the last bit). Once compiled, a Problem keeps its native code for
          later solves.

        The GIL is released while the solver runs. A first Ctrl-C (SIGINT, or SIGTERM) stops the
        solve at the end of the current iteration and returns the last iterate with status
        "interrupted" (``belay solve``'s handling); a second one ends the process at once.
        """
        warm_text = None
        warm_name = ""
        if isinstance(warm_start, Result):
            warm_text = json.dumps(warm_start.document)
            warm_name = warm_start.source or "<Result>"
        elif warm_start is not None:
            warm_name = os.fspath(warm_start)
            warm_text = _belay.read_result(warm_name)
        solution = self._impl.solve(
            warm_text, warm_name, bool(warm_duals), solver,
            None if options is None else dict(options), float(time_limit), callback,
            int(threads), bool(jit),
        )
        return Result(json.loads(solution.text()), _solution=solution)

    def __repr__(self) -> str:
        return f"<belay.Problem {self.file or '(from a dict)'}>"


def load(path, set: Overrides = None, plugin_dirs: Iterable = ()) -> Problem:
    """A problem from a config file (YAML), its base overlays merged and the overrides ``set``
    applied (``belay solve FILE --set ...``). Plugins are found as by the command line
    (BELAY_PLUGIN_PATH, the build tree, the install prefix), after ``plugin_dirs``."""
    return Problem(_belay.Problem.load(os.fspath(path), overrides(set), _dirs(plugin_dirs)))
