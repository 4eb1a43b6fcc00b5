"""A node whose middleware teardown hangs still exits, promptly, with its code and one line."""
from __future__ import annotations

import signal
import subprocess
import sys
import time

SCRIPT = '''
import sys, time
from pkblc_ros.ros import node_main

class Stuck(node_main.PkblcNode):
    def __init__(self):
        super().__init__('stuck')
        print('ready', flush=True)

    def destroy_node(self):
        time.sleep(60.0)          # a teardown that never returns in time

node_main.TEARDOWN_GRACE = 1.0
sys.exit(node_main.main_for(Stuck, sys.argv, prog='stuck'))
'''


IN_PROCESS = '''
import time
from pkblc_ros.ros import node_main

class Quick(node_main.PkblcNode):
    def __init__(self):
        super().__init__('quick')
        self.done = True

node_main.TEARDOWN_GRACE = 0.5
assert node_main.main_for(Quick, [], prog='quick') == 0
time.sleep(1.5)            # the caller lives on past the grace: the watch was called off
print('alive', flush=True)
'''


def test_called_in_process_the_caller_outlives_the_grace() -> None:
    res = subprocess.run([sys.executable, '-c', IN_PROCESS], capture_output=True, text=True,
                         timeout=30.0)
    assert res.returncode == 0, res.stderr
    assert res.stdout.strip() == 'alive'
    assert 'teardown' not in res.stderr


def test_a_hung_teardown_ends_the_process_with_the_nodes_code_and_one_line() -> None:
    proc = subprocess.Popen([sys.executable, '-c', SCRIPT], stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True)
    try:
        assert proc.stdout is not None and proc.stdout.readline().strip() == 'ready'
        t0 = time.monotonic()
        proc.send_signal(signal.SIGINT)
        code = proc.wait(timeout=20.0)
        took = time.monotonic() - t0
    finally:
        if proc.poll() is None:
            proc.kill()
    err = proc.stderr.read() if proc.stderr is not None else ''
    assert code == 0, err
    assert took < 15.0                     # the grace (1 s), not the 60 s the teardown wanted
    assert 'stuck: teardown did not finish within 1 s; exiting' in err
    assert 'Traceback' not in err
