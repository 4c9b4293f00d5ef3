#!/usr/bin/env python3
"""Writes the seed corpora of tests/fuzz/ (corpus/<target>/seed-*). Run from anywhere:
   python3 tests/fuzz/make_seeds.py
The byte layouts follow ByteReader in fuzz_input.hpp and each target's LLVMFuzzerTestOneInput.
Inputs found by fuzzing are kept next to the seeds as corpus/<target>/regression-* (never
regenerated here)."""
import math
import os
import struct

HERE = os.path.dirname(os.path.abspath(__file__))


def raw(x):  # ByteReader::any_double, tag 0: raw IEEE bits
    return bytes([0]) + struct.pack('<d', x)


def special(i):  # tag 1: specials[i] (0, -0, 1, -1, inf, -inf, nan, max, lowest, ...)
    return bytes([1 + 4 * i])


def vec(v):
    return b''.join(raw(x) for x in v)


def write(target, name, data):
    d = os.path.join(HERE, 'corpus', target)
    os.makedirs(d, exist_ok=True)
    with open(os.path.join(d, 'seed-' + name), 'wb') as f:
        f.write(data)


# --- fuzz_so3: mode byte, then 9 (matrix) or 4 (quaternion) doubles, then the tolerance ----
ident = [1, 0, 0, 0, 1, 0, 0, 0, 1]
write('fuzz_so3', 'identity', bytes([0]) + vec(ident) + bytes([0]))
write('fuzz_so3', 'reflection', bytes([0]) + vec([1, 0, 0, 0, 1, 0, 0, 0, -1]) + bytes([0]))
write('fuzz_so3', 'rz90-custom-tol', bytes([0]) + vec([0, -1, 0, 1, 0, 0, 0, 0, 1]) +
      bytes([1]) + raw(1e-3))
write('fuzz_so3', 'nan-entry', bytes([0]) + vec(ident[:4]) + special(6) + vec(ident[5:]) +
      bytes([0]))
# mode 2: exp(w) of three finite doubles, then 9 perturbations scaled by 1e-7
write('fuzz_so3', 'near-rotation', bytes([2]) + vec([0.3, -1.2, 2.9]) +
      vec([1, -2, 3, 0.5, 0, 0, 0, 4, -1]) + bytes([0]))
write('fuzz_so3', 'near-pi', bytes([2]) + vec([3.14159265, 0, 0]) + vec([0.1] * 9) + bytes([0]))
write('fuzz_so3', 'quaternion', bytes([1]) + vec([0.5, 0.5, 0.5, 0.5]) + bytes([0]))
write('fuzz_so3', 'quaternion-negative-w', bytes([1]) + vec([-0.6, 0, 0.8, 0]) + bytes([0]))
write('fuzz_so3', 'quaternion-zero-custom-tol', bytes([1]) + vec([0, 0, 0, 0]) + bytes([1]) +
      raw(2.0))

# --- fuzz_approx: mode, t0, V, V', V'', [D], x0 (2 finite doubles), then (how, t) pairs ----
ex9 = ([1.005, 0.006, -0.01], [-0.005, -0.00449, 0.0], [0.001, -0.005, 0.005])
ex10 = ([1, 0.05, 0], [0, 0, 0.025], [0.0125, 0.0125, 0.0125])


def approx(t0, data, D=None, times=(1.0, 4.0, 6.0)):
    b = bytes([1 if D is not None else 0]) + raw(t0) + b''.join(vec(v) for v in data)
    if D is not None:
        b += vec(D)
    b += vec([0.0, 0.0])
    for t in times:
        b += bytes([1]) + raw(t)  # offsets from t0
    return b


write('fuzz_approx', 'example9', approx(0.0, ex9, times=(0.5, 5.0, 25.0)))
write('fuzz_approx', 'example10', approx(0.0, ex10))
write('fuzz_approx', 'example10-D', approx(2.0, ex10, D=[1, 0, 0], times=(-1.0, 3.0, 1e4)))
write('fuzz_approx', 'beta-zero', approx(0.0, ([1, 0, 0], [0, 0.1, 0], [0.2, 0, 0])))
write('fuzz_approx', 'geodesic', approx(0.0, ([0, 0, 1], [0, 0, 0.1], [0, 0, 0.01])))
write('fuzz_approx', 'tiny-d', approx(0.0, ex10, D=[1e-170, 0, 0]))
write('fuzz_approx', 'huge-t', approx(0.0, ex10, times=(1e15, 1e300, -1e300)))

# --- fuzz_geometric: mode, t0, V, V', V'', x0 (2 doubles), n, (how, v) pairs, options ------


def geometric(mode, data, offsets, options=b''):
    b = bytes([mode]) + raw(0.0) + b''.join(vec(v) for v in data) + vec([0.1, 0.2])
    b += bytes([len(offsets) - 1])
    for dt in offsets:
        b += bytes([1]) + raw(dt)
    return b + options


u16 = lambda n: struct.pack('<H', n)
write('fuzz_geometric', 'fixed-example10', geometric(0, ex10, [1, 1, 2], u16(1100)))
write('fuzz_geometric', 'fixed-steps', geometric(2, ex9, [0.5, 4.5], raw(50.0) + u16(600)))
write('fuzz_geometric', 'adaptive-example9', geometric(1, ex9, [1, 4, 5], u16(1100)))
write('fuzz_geometric', 'adaptive-tols',
      geometric(1 | 2 | 4 | 8, ex10, [2, 3], raw(1e-8) + raw(1e-12) + raw(0.01) + u16(1100)))
write('fuzz_geometric', 'huge-data', geometric(0, ([1e150, 0, 0], [0, 1e150, 0], [0, 0, 1]),
                                               [1.0], u16(1100)))

# --- fuzz_rcubic_eval: the arguments, NUL-separated ------------------------------------------
EX10 = ['--V', '1,0.05,0', '--dV', '0,0,0.025', '--ddV', '0.0125,0.0125,0.0125']
EX9 = ['--V', '1.005,0.006,-0.01', '--dV', '-0.005,-0.00449,0', '--ddV', '0.001,-0.005,0.005']
cli = {
    'numeric': ['--method', 'numeric'] + EX10 + ['--times', '0:0.5:10'],
    'numeric-tols': ['--method', 'numeric'] + EX9 + ['--times', '0,1,5', '--rtol', '1e-12',
                                                     '--atol', '1e-15'],
    'numeric-x0': ['--method', 'numeric', '--V', '0,0,1', '--dV', '0,0,0', '--ddV', '0,0,0',
                   '--t0', '1', '--x0', '0,-1,0,1,0,0,0,0,1', '--times', '1,2'],
    'approx': ['--method', 'approx'] + EX10 + ['--times', '0,1,4,6'],
    'approx-order1-D': ['--method', 'approx', '--order', '1', '--D=1,0,0'] + EX10 +
                       ['--times=0:0.25:3'],
    'approx-d-zero': ['--method', 'approx', '--V', '0,0,0', '--dV', '0,0,1', '--ddV', '1,0,0',
                      '--times', '1'],
    'geometric': ['--method', 'geometric'] + EX9 + ['--steps', '50', '--times', '0:1:5'],
    'help': ['--help'],
    'bad-number': ['--method', 'numeric', '--V', '1,nan,0', '--dV', '0,0,0', '--ddV', '0,0,0',
                   '--times', '1'],
}
for name, args in cli.items():
    write('fuzz_rcubic_eval', name, '\0'.join(args).encode())

# --- fuzz_rcubic_spline: the arguments, NUL-separated, then "\0\0", then the --keys CSV -------
KEYS = ('t,qw,qx,qy,qz\n0,1,0,0,0\n1,0.8775825618903728,0.479425538604203,0,0\n'
        '2,0.5,0.5,0.5,0.5\n3,0,0,1,0\n4.5,-0.5,0.5,0.5,-0.5\n')
KEYS3 = 't,qw,qx,qy,qz\n0,1,0,0,0\n1,0.8775825618903728,0.479425538604203,0,0\n2,0.5,0.5,0.5,0.5\n'
# the same rotations with q -> -q on rows 2 and 4, spaces and CRLF line ends
FLIPPED = ('t, qw, qx, qy, qz\r\n0,1,0,0,0\r\n1,-0.8775825618903728,-0.479425538604203,0,0\r\n'
           '2,0.5,0.5,0.5,0.5\r\n3, 0, 0, -1, 0\r\n4.5,-0.5,0.5,0.5,-0.5\r\n\r\n')
# turns of pi - 1e-9 and exactly pi about z between keys (the principal angle is ambiguous)
c, s = math.cos((math.pi - 1e-9) / 2), math.sin((math.pi - 1e-9) / 2)
NEAR_PI = 't,qw,qx,qy,qz\n0,1,0,0,0\n1,%r,0,0,%r\n2,0,0,0,1\n3,1,0,0,0\n' % (c, s)
NAT = ['--keys', '-', '--bc', 'natural']
spline = {
    'natural-samples': (NAT + ['--samples', '37'], KEYS),
    'natural-times': (NAT + ['--times', '0,1,2,3,4.5'], KEYS),
    'clamped': (['--keys=-', '--bc', 'clamped', '--w0', '0.5,0,0', '--w1', '0,0,-1',
                 '--times', '0:0.25:4.5'], KEYS),
    'natural-clamped': (['--keys', '-', '--bc', 'natural-clamped', '--w1=1,2,3', '--samples',
                         '5', '--tol', '1e-12'], KEYS),
    'clamped-natural': (['--keys', '-', '--bc', 'clamped-natural', '--w0', '0,0,0',
                         '--samples', '3'], KEYS),
    'sign-flips-crlf': (NAT + ['--samples', '10'], FLIPPED),
    'near-pi': (NAT + ['--samples', '13'], NEAR_PI),
    'two-keys': (NAT + ['--samples', '2'],
                 't,qw,qx,qy,qz\n0,1,0,0,0\n1,0.7071067811865476,0.7071067811865476,0,0\n'),
    'tiny-interval': (NAT + ['--samples', '2'], 't,qw,qx,qy,qz\n0,1,0,0,0\n1e-9,0,1,0,0\n'),
    'help': (['--help'], ''),
    'bad-header': (NAT + ['--samples', '3'], 't,qx,qy,qz,qw\n0,1,0,0,0\n1,1,0,0,0\n'),
    'bad-field-count': (NAT + ['--samples', '3'], 't,qw,qx,qy,qz\n0,1,0,0\n1,1,0,0,0\n'),
    'bad-number': (NAT + ['--samples', '3'], 't,qw,qx,qy,qz\n0,1,0,0,0\n1,nan,0,0,0\n'),
    'not-unit': (NAT + ['--samples', '3'], 't,qw,qx,qy,qz\n0,1,0,0,0\n1,2,0,0,0\n'),
    'times-not-increasing': (NAT + ['--samples', '3'], 't,qw,qx,qy,qz\n0,1,0,0,0\n0,1,0,0,0\n'),
    'one-key': (NAT + ['--samples', '3'], 't,qw,qx,qy,qz\n0,1,0,0,0\n'),
    'empty': (NAT + ['--samples', '3'], ''),
    'bad-bc': (['--keys', '-', '--bc', 'free', '--samples', '3'], KEYS),
    'w0-without-clamp': (NAT + ['--w0', '1,0,0', '--samples', '3'], KEYS),
    'clamped-missing-w1': (['--keys', '-', '--bc', 'clamped', '--w0', '1,0,0', '--samples',
                            '3'], KEYS),
    'samples-and-times': (NAT + ['--samples', '3', '--times', '0,1'], KEYS),
    'times-outside': (NAT + ['--times', '-1,5'], KEYS),
    'too-many-samples': (NAT + ['--samples', '100000'], KEYS),
    'bad-tol': (NAT + ['--samples', '3', '--tol', '-1'], KEYS),
    'unknown-option': (NAT + ['--samples', '3', '--order', '2'], KEYS),
    # no arguments: the synopsis on stderr, exit status 2
    'no-arguments': ([], ''),
    # the planning options (retiming, knot times, --knots-out, --frame, --normalize)
    'max-rate-segments': (NAT + ['--samples', '9', '--max-rate', '0.8'], KEYS),
    'max-accel-uniform': (NAT + ['--samples', '9', '--max-accel=0.5', '--retime', 'uniform'],
                          KEYS),
    'both-limits-clamped': (['--keys', '-', '--bc', 'clamped', '--w0', '0.4,-0.2,0.1', '--w1',
                             '0,0,0.3', '--times', '0,1', '--max-rate', '0.8', '--max-accel',
                             '0.5'], KEYS),
    # 3 keys converge within the fuzzer's 8 iterations; the 5 of KEYS do not (a rejection)
    'optimise-times': (NAT + ['--samples', '5', '--optimise-times'], KEYS3),
    'optimise-and-retime': (NAT + ['--samples', '5', '--optimise-times', '--max-rate', '1',
                                   '--retime', 'uniform', '--knots-out', 'knots.csv'], KEYS3),
    'optimise-not-converged': (NAT + ['--samples', '5', '--optimise-times'], KEYS),
    'frame-world': (NAT + ['--samples', '7', '--frame', 'world'], KEYS),
    'normalize': (NAT + ['--samples', '3', '--normalize'],
                  't,qw,qx,qy,qz\n0,2,0,0,0\n1,0,0.25,0,0\n2,1e-300,0,1e-300,0\n'),
    'retime-without-limit': (NAT + ['--samples', '3', '--retime', 'segments'], KEYS),
    'bad-max-rate': (NAT + ['--samples', '3', '--max-rate', '0'], KEYS),
    'accel-limit-at-rest': (NAT + ['--samples', '3', '--max-accel', '1'],
                            't,qw,qx,qy,qz\n0,1,0,0,0\n1,1,0,0,0\n'),
    # periodic ends: a closed loop (the last key is -q_0), and one that does not close
    'periodic-loop': (['--keys', '-', '--bc', 'periodic', '--samples', '7'],
                      KEYS + '6,-1,0,0,0\n'),
    'periodic-open': (['--keys', '-', '--bc', 'periodic', '--samples', '3'], KEYS),
}
for name, (args, body) in spline.items():
    write('fuzz_rcubic_spline', name, '\0'.join(args).encode() + b'\0\0' + body.encode())
