"""Several instances, and memory over many instances and steps."""

from fmu import run_isolated


def test_two_instances_with_different_parameters_stay_independent():
    rc, out, err = run_isolated(r'''
lib = Library()
def alone(params):
    c = lib.start(CS, params=params)
    t, out = 0.0, []
    for _ in range(200):
        assert lib.fmi2DoStep(c, t, 0.05, 0) == OK
        t += 0.05
        out.append(lib.state_bytes(c))
    lib.fmi2FreeInstance(c)
    return out
pa, pb = {"q": 0.01}, {"q": 0.02, "delta": 8.0, "r": 0.7}
ra, rb = alone(pa), alone(pb)
a, b = lib.start(CS, params=pa, name=b"a"), lib.start(CS, params=pb, name=b"b")
t, ga, gb = 0.0, [], []
for _ in range(200):
    assert lib.fmi2DoStep(a, t, 0.05, 0) == OK
    assert lib.fmi2DoStep(b, t, 0.05, 0) == OK
    t += 0.05
    ga.append(lib.state_bytes(a)); gb.append(lib.state_bytes(b))
assert ga == ra and gb == rb and ra != rb
print("INDEPENDENT")
''')
    assert rc == 0, err
    assert "INDEPENDENT" in out


def test_instantiate_free_cycles_do_not_grow_memory():
    rc, out, err = run_isolated(r'''
lib = Library()
def cycle(n):
    for _ in range(n):
        c = lib.start(CS)
        assert lib.fmi2DoStep(c, 0.0, 0.01, 0) == OK
        lib.fmi2FreeInstance(c)
cycle(200)
before = rss_kib()
cycle(1000)
growth = rss_kib() - before
print("GROWTH", growth)
assert growth < 256, growth
''')
    assert rc == 0, err + out


def test_many_steps_do_not_grow_memory():
    rc, out, err = run_isolated(r'''
lib = Library()
c = lib.start(CS)
t, h = 0.0, 2e-4
def run(n):
    global t
    for _ in range(n):
        assert lib.fmi2DoStep(c, t, h, 0) == OK
        t += h
run(10000)
before = rss_kib()
run(90000)
growth = rss_kib() - before
print("GROWTH", growth, "t", t)
assert growth < 256, growth
''', timeout=600)
    assert rc == 0, err + out
