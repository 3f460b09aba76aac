#!/usr/bin/env python3
"""Checks that the single-precision path computes in f32 only.

Reads the optimized LLVM IR of `generated/examples/f32_probe.rs` and, for
every function whose name holds `f32_probe` and every function of the
module it reaches by calls, reports each instruction that mentions a
`double` (an f64 value, operation, conversion or call) or calls an f64
routine by name (`llvm.*.f64`, the C library's `sin`, `cos`, `sqrt`, ...,
the ARM EABI's `__aeabi_d*` soft-float helpers). On a single-precision FPU
each of those is a software routine.

    python3 tests/no_double.py FILE.ll       # exit 1 and a list if any
    python3 tests/no_double.py --self-test   # the checker on two snippets

A callee only declared in the module (defined in another crate, such as
libm's `sincosf` fallback beyond |x| > 4096) is checked by its signature
only: a `double` there is reported at the call.
"""

import re
import sys

DEFINE = re.compile(r'^define\b[^@]*@("?[^"(\s]+"?)\(')
CALL = re.compile(r'@("?[\w.$"]+"?)\(')
F64_ROUTINES = re.compile(
    r'@(llvm\.[\w.]*\.f64|sin|cos|tan|sqrt|exp|log|pow|atan2|hypot|fabs|fmin|fmax|'
    r'floor|ceil|sincos|__aeabi_d\w+|__\w+df\d?)\(')
DOUBLE = re.compile(r'\bdouble\b')


def functions(text):
    """`{name: [lines of its body]}` of every function defined in `text`."""
    found, name, body = {}, None, []
    for line in text.splitlines():
        if name is None:
            match = DEFINE.match(line)
            if match:
                name, body = match.group(1).strip('"'), [line]
                if line.rstrip().endswith('}'):
                    found[name], name = body, None
        else:
            body.append(line)
            if line.startswith('}'):
                found[name], name = body, None
    return found


def violations(text, root='f32_probe'):
    """`[(function, line)]` of every f64 use reachable from the roots."""
    defined = functions(text)
    roots = [name for name in defined if root in name]
    if not roots:
        raise SystemExit(f'no function named like `{root}` in the IR: not the probe\'s IR?')
    seen, stack, found = set(), list(roots), []
    while stack:
        name = stack.pop()
        if name in seen:
            continue
        seen.add(name)
        for line in defined[name][1:]:
            if DOUBLE.search(line) or F64_ROUTINES.search(line):
                found.append((name, line.strip()))
            for callee in CALL.findall(line):
                callee = callee.strip('"')
                if callee in defined and callee not in seen:
                    stack.append(callee)
    return sorted(set(found)), len(roots), len(seen)


CLEAN = """
define internal void @_ZN9f32_probe9f32_probe17h1E(ptr %x) {
start:
  %a = load float, ptr %x
  %b = fmul float %a, 2.0
  call void @helper(float %b)
  ret void
}
define internal void @helper(float %v) {
  %s = call float @llvm.sqrt.f32(float %v)
  ret void
}
"""

POLLUTED = CLEAN.replace(
    '  %s = call float @llvm.sqrt.f32(float %v)',
    '  %w = fpext float %v to double\n  %s = call double @llvm.sqrt.f64(double %w)')


def self_test():
    clean, roots, reached = violations(CLEAN)
    assert clean == [] and roots == 1 and reached == 2, (clean, roots, reached)
    polluted, _, _ = violations(POLLUTED)
    assert [name for name, _ in polluted] == ['helper', 'helper'], polluted
    print('no_double self-test: a clean f32 body passes, an f64 one two calls away fails')


def main(argv):
    if argv == ['--self-test']:
        self_test()
        return 0
    if len(argv) != 1:
        print(__doc__, file=sys.stderr)
        return 2
    with open(argv[0], encoding='utf-8') as file:
        text = file.read()
    found, roots, reached = violations(text)
    for name, line in found:
        print(f'f64 in the f32 path: {name}: {line}')
    if found:
        print(f'{len(found)} f64 instruction(s) in {len({n for n, _ in found})} function(s) '
              f'reached from {roots} probes', file=sys.stderr)
        return 1
    print(f'no f64 in the f32 path: {roots} probes, {reached} functions reached')
    return 0


if __name__ == '__main__':
    sys.exit(main(sys.argv[1:]))
