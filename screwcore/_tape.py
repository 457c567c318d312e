"""Recording a component-wise computation once and replaying it on arrays (a tape).

A component kernel (see _components) spends most of its time, on a batch, deciding in Python which
products vanish (ZERO, ONE) and calling numpy. For one robot those decisions are always the same, so the
kernel is run once on symbols (Sym): every product and sum that survives is recorded as one numpy ufunc
call. The tape is then replayed on each block of a batch with preallocated work buffers, reused from call to
call (register allocation by last use, so a buffer is recycled as soon as its value is dead; an operation
repeated on the same operands is recorded once): no Python
decisions, no fresh allocations (and their page faults), and a working set of a few hundred kilobytes that
stays in cache.

    tape = record(kernel, n_inputs)       # kernel(inputs) -> outputs, on lists of components
    out = tape.run(inputs)                # inputs: arrays (B,); out: (n_outputs, B)
"""

from __future__ import annotations

import numpy as np

from ._components import ONE, ZERO

_MUL, _ADD, _SUB = np.multiply, np.add, np.subtract


class Sym:
    """A value computed by the recorded kernel: register `reg` of `tape` (never ZERO or ONE)."""

    __slots__ = ("tape", "reg")
    __array_ufunc__ = None  # numpy arrays and scalars defer to the methods below

    def __init__(self, tape: _Recorder, reg: int):
        self.tape, self.reg = tape, reg

    def _op(self, f, a, b) -> Sym:
        return self.tape.op(f, a, b)

    def __mul__(self, other):
        if other is ZERO:
            return ZERO
        if other is ONE:
            return self
        return self._op(_MUL, self, other)

    __rmul__ = __mul__

    def __add__(self, other):
        if other is ZERO:
            return self
        return self._op(_ADD, self, other)

    __radd__ = __add__

    def __sub__(self, other):
        if other is ZERO:
            return self
        return self._op(_SUB, self, other)

    def __rsub__(self, other):
        return self._op(_SUB, other, self)

    def __neg__(self):
        return self._op(_SUB, 0.0, self)

    def __truediv__(self, other):
        return self._op(np.divide, self, other)

    def __rtruediv__(self, other):
        return self._op(np.divide, other, self)


class _Recorder:
    def __init__(self, n_inputs: int):
        self.n_inputs = n_inputs
        self.ops: list[tuple] = []  # (ufunc, out register, a, b): a, b registers (int) or Python floats
        self.count = n_inputs
        self.known: dict[tuple, Sym] = {}  # (ufunc, a, b) -> its value: a repeated operation is recorded once

    def op(self, f, a, b) -> Sym:
        a = a.reg if isinstance(a, Sym) else float(a)
        b = b.reg if isinstance(b, Sym) else float(b)
        key = (f, a, b) if f not in (_MUL, _ADD) or repr(a) <= repr(b) else (f, b, a)  # a·b = b·a, a + b = b + a
        out = self.known.get(key)
        if out is None:
            out = self.known[key] = Sym(self, self.count)
            self.count += 1
            self.ops.append((f, out.reg, a, b))
        return out


class Tape:
    """A recorded kernel: inputs are registers 0..n_inputs-1; outputs are registers or constants (floats).

    Values that are outputs are computed straight into their row of the staging array (n_outputs, B) that
    run returns; the others into work buffers, a buffer being reused as soon as its value is dead."""

    def __init__(self, recorder: _Recorder, outputs: list):
        self.n_inputs = n_in = recorder.n_inputs
        self.outputs = [o.reg if isinstance(o, Sym) else float(o) for o in outputs]
        staged = {}  # computed register -> its staging row (the first output that names it)
        for k, o in enumerate(self.outputs):
            if isinstance(o, int) and o >= n_in:
                staged.setdefault(o, k)
        self.copies = [(k, o) for k, o in enumerate(self.outputs) if not (isinstance(o, int) and staged.get(o) == k)]
        last = {}
        for k, (_, _, a, b) in enumerate(recorder.ops):
            for x in (a, b):
                if isinstance(x, int):
                    last[x] = k
        # linear-scan allocation of work buffers (a dying operand's buffer may take the result: in-place ufuncs)
        self.place: dict[int, tuple[str, int]] = {}
        free: list[int] = []
        n_slots = 0
        for k, (_, o, a, b) in enumerate(recorder.ops):
            for x in {a, b}:
                if isinstance(x, int) and x >= n_in and x not in staged and last.get(x) == k:
                    free.append(self.place[x][1])
            if o in staged:
                self.place[o] = ("staging", staged[o])
            else:
                if free:
                    slot = free.pop()
                else:
                    slot, n_slots = n_slots, n_slots + 1
                self.place[o] = ("work", slot)
        self.n_slots = n_slots
        self.program = recorder.ops
        self._cache: dict[int, tuple] = {}

    def __len__(self) -> int:
        return len(self.program)

    def _arrays(self, size: int):
        """(work buffers, staging array, a view per computed register), allocated once per size, reused."""
        got = self._cache.get(size)
        if got is None:
            if len(self._cache) > 4:
                self._cache.clear()
            work = np.empty((max(self.n_slots, 1), size))
            staging = np.empty((len(self.outputs), size))
            places = (self.place[o] for _, o, _, _ in self.program)
            views = [(staging if where == "staging" else work)[i] for where, i in places]
            got = self._cache[size] = (work, staging, views)
        return got

    def run(self, inputs) -> np.ndarray:
        """Evaluate on arrays: inputs (n_inputs arrays of shape (B,)); returns the outputs as rows of an array
        (n_outputs, B), reused by the next call of the same size (copy what must outlive it)."""
        _, staging, views = self._arrays(len(inputs[0]))
        rows = list(inputs) + views
        for f, o, a, b in self.program:
            f(rows[a] if a.__class__ is int else a, rows[b] if b.__class__ is int else b, out=rows[o])
        for k, src in self.copies:
            staging[k] = rows[src] if src.__class__ is int else src
        return staging


def record(kernel, n_inputs: int) -> Tape:
    """Run kernel(inputs) once on symbols; kernel returns a flat list of output components."""
    rec = _Recorder(n_inputs)
    outputs = kernel([Sym(rec, i) for i in range(n_inputs)])
    return Tape(rec, outputs)
