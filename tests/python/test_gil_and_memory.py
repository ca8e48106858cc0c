"""The GIL is released during long calls (measured: two threads' calls
overlap in time), and 10 000 calls leave no references and no memory behind."""

import gc
import subprocess
import sys
import threading
import time

import uavsec


def test_two_threads_evaluating_at_once_overlap(paper, robust_plan_path):
    plan = uavsec.Plan.from_csv(str(robust_plan_path), paper)

    def one_try():
        calling = threading.Event()
        other = {}

        def second():  # a second thread's evaluate, started once the first one is calling
            calling.wait()
            other["start"] = time.perf_counter()
            uavsec.evaluate(paper, plan, worst_case=False)  # ~1 ms
            other["end"] = time.perf_counter()

        t = threading.Thread(target=second)
        t.start()
        start = time.perf_counter()
        calling.set()
        uavsec.evaluate(paper, plan, certify=True)  # ~0.2 s of C++ work
        end = time.perf_counter()
        t.join()
        # Were the GIL held through the first call's C++ work, the second
        # thread could not run a line of Python until that work was done: it
        # would start after nearly all of the call (what is left is making the
        # result's numpy columns). Released, it starts at once, then both run.
        return other["start"] - start < 0.5 * (end - start) and other["end"] < end

    # Held, the GIL fails every try; released, an overloaded machine may
    # still leave the second thread unscheduled for 0.2 s once.
    assert any(one_try() for _ in range(3))


def rss_bytes():
    with open("/proc/self/statm") as f:
        return int(f.read().split()[1]) * 4096


def test_ten_thousand_calls_leave_nothing_behind(paper, direct_plan):
    q, phi, w = direct_plan.q, direct_plan.phi, direct_plan.w
    fast = q.copy()
    fast[10] += [40.0, 0.0, 0.0]  # a plan that breaks the speed rule

    def calls(n):
        for _ in range(n):
            p = uavsec.Plan(q, phi, w)
            uavsec.evaluate(paper, p, worst_case=False)
            s = paper.replace(**{"jammer.power_w": 5.0})
            s.to_dict()
            try:  # the error paths: an InvalidPlanError with its violations, a ValueError
                uavsec.evaluate(paper, uavsec.Plan(fast, phi, w), worst_case=False)
            except uavsec.InvalidPlanError as e:
                assert len(e.violations) == 2
            try:
                paper.replace(**{"jammer.power_w": -1.0})
            except ValueError:
                pass

    calls(500)  # warm: the allocator's pools, the module's first-use objects
    gc.collect()
    refs = (sys.getrefcount(paper), sys.getrefcount(direct_plan), sys.getrefcount(q), sys.getrefcount(w))
    objects = len(gc.get_objects())
    before = rss_bytes()
    calls(10_000)
    gc.collect()
    grown = rss_bytes() - before
    assert (sys.getrefcount(paper), sys.getrefcount(direct_plan), sys.getrefcount(q), sys.getrefcount(w)) == refs
    assert len(gc.get_objects()) <= objects + 50
    # A leak of one plan per loop (40 x 16 complex, ~11 kB) would be 110 MB;
    # of 100 bytes per loop, 1 MB. Allowed: the allocator's noise, 2 MB.
    assert grown < 2 * 1024 * 1024, grown


def test_forked_workers_while_another_thread_plans(tmp_path):
    # montecarlo's replan workers are forked processes. A fork while another
    # Python thread is inside IPOPT or CSDP (their locks held) would leave
    # the child's locks held for good: its first solve, and the parent
    # waiting for it, would hang. The solvers' locks make a fork wait.
    script = tmp_path / "race.py"
    script.write_text("""
import threading, uavsec
s = uavsec.Scenario.paper()
stop = threading.Event()
def plan_forever():
    while not stop.is_set():
        uavsec.plan(s, "proposed")  # its trajectory block: IPOPT most of the time
t = threading.Thread(target=plan_forever)
t.start()
for _ in range(4):  # each call forks two workers, which solve too
    m = uavsec.montecarlo(s, ["proposed"], samples=2, mode="replan", threads=2, trials="none")
    assert m["summary"]["samples"] == 2
stop.set()
t.join()
print("done")
""")
    p = subprocess.run([sys.executable, str(script)], capture_output=True, text=True, timeout=300)
    assert p.returncode == 0 and p.stdout == "done\n", p.stderr
