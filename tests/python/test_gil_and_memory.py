"""The GIL is released during long calls (measured: two threads' calls
overlap in time), and 10 000 calls leave no references and no memory behind."""

import gc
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
        # would start after ~98 % of the call (what is left is json.loads of
        # the result). Released, it starts at once, then both calls run.
        return other["start"] - start < 0.5 * (end - start) and other["end"] < end

    # Held, the GIL fails every try; released, an overloaded machine may
    # still leave the second thread unscheduled for 0.2 s once.
    assert any(one_try() for _ in range(3))


def rss_bytes():
    with open("/proc/self/statm") as f:
        return int(f.read().split()[1]) * 4096


def test_ten_thousand_calls_leave_nothing_behind(paper, direct_plan):
    q, phi, w = direct_plan.q, direct_plan.phi, direct_plan.w

    def calls(n):
        for _ in range(n):
            p = uavsec.Plan(q, phi, w)
            uavsec.evaluate(paper, p, worst_case=False)
            s = paper.replace(**{"jammer.power_w": 5.0})
            s.to_dict()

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
    # A leak of one plan per call (40 x 16 complex, ~11 kB) would be 110 MB;
    # of 100 bytes per call, 1 MB. Allowed: the allocator's noise, 2 MB.
    assert grown < 2 * 1024 * 1024, grown
