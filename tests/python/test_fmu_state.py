"""FMU state: get/set, serialize into another process, refusal of bad blobs."""

from fmu import run_isolated

SETUP = r'''
import ctypes as C
lib = Library()
c = lib.start(CS, params={"q": 0.012})
t = 0.0
def steps(n, h=0.1):
    global t
    out = []
    for _ in range(n):
        assert lib.fmi2DoStep(c, t, h, 0) == OK, lib.errors()
        t += h
        out.append(lib.state_bytes(c))
    return out
steps(30)
st = C.c_void_p()
assert lib.fmi2GetFMUstate(c, C.byref(st)) == OK
t0 = t
'''


def test_get_step_set_step_is_bit_identical():
    rc, out, err = run_isolated(SETUP + r'''
a = steps(40)
assert lib.fmi2SetFMUstate(c, st) == OK
t = t0
b = steps(40)
assert a == b
assert a[0] != a[-1]
print("SAME")
''')
    assert rc == 0, err
    assert "SAME" in out


def test_serialized_state_restores_in_a_fresh_process(tmp_path):
    blob, expected = tmp_path / "state.bin", tmp_path / "expected.txt"
    rc, out, err = run_isolated(SETUP + r'''
size = C.c_size_t()
assert lib.fmi2SerializedFMUstateSize(c, st, C.byref(size)) == OK
buf = C.create_string_buffer(size.value)
assert lib.fmi2SerializeFMUstate(c, st, buf, size) == OK
open(%r, "wb").write(buf.raw)
open(%r, "w").write("\n".join(x.hex() for x in steps(40)))
''' % (str(blob), str(expected)))
    assert rc == 0, err
    rc, out, err = run_isolated(r'''
import ctypes as C
lib = Library()
c = lib.instantiate(CS)
data = open(%r, "rb").read()
st = C.c_void_p()
assert lib.fmi2DeSerializeFMUstate(c, data, len(data), C.byref(st)) == OK, lib.errors()
assert lib.fmi2SetFMUstate(c, st) == OK
tr = (C.c_double * 1)()
assert lib.fmi2GetRealStatus(c, 2, tr) == OK
t = tr[0]
got = []
for _ in range(40):
    assert lib.fmi2DoStep(c, t, 0.1, 0) == OK, lib.errors()
    t += 0.1
    got.append(lib.state_bytes(c).hex())
assert "\n".join(got) == open(%r).read()
print("RESTORED")
''' % (str(blob), str(expected)))
    assert rc == 0, err
    assert "RESTORED" in out


def test_truncated_altered_and_foreign_blobs_are_refused():
    rc, out, err = run_isolated(SETUP + r'''
size = C.c_size_t()
assert lib.fmi2SerializedFMUstateSize(c, st, C.byref(size)) == OK
buf = C.create_string_buffer(size.value)
assert lib.fmi2SerializeFMUstate(c, st, buf, size) == OK
blob = buf.raw
bad = [blob[:n] for n in range(0, len(blob), 7)] + [blob[:-1], blob + b"\0", b"garbage" * 20]
for i in range(len(blob)):
    spoiled = bytearray(blob); spoiled[i] ^= 0x10; bad.append(bytes(spoiled))
before = lib.state_bytes(c)
for b in bad:
    s2 = C.c_void_p()
    n = len(lib.errors())
    assert lib.fmi2DeSerializeFMUstate(c, b, len(b), C.byref(s2)) == ERROR
    assert not s2.value
    assert len(lib.errors()) == n + 1, "each refusal is logged"
# A Model Exchange state is foreign to a Co-Simulation instance.
me = lib.start(ME)
ms = C.c_void_p()
assert lib.fmi2GetFMUstate(me, C.byref(ms)) == OK
assert lib.fmi2SerializedFMUstateSize(me, ms, C.byref(size)) == OK
mbuf = C.create_string_buffer(size.value)
assert lib.fmi2SerializeFMUstate(me, ms, mbuf, size) == OK
s3 = C.c_void_p()
assert lib.fmi2DeSerializeFMUstate(c, mbuf.raw, size.value, C.byref(s3)) == ERROR
# A state pointer of another instance is refused too.
assert lib.fmi2SetFMUstate(c, ms) == ERROR
assert lib.state_bytes(c) == before, "refusals change nothing"
print("REFUSED", len(bad))
''')
    assert rc == 0, err
    assert "REFUSED" in out
