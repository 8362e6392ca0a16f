"""The counting checks of the program's script tests (cli_test.py,
report_test.py): check() prints ok or FAIL per property, finish() the
totals and exits non-zero when one failed."""
import sys

passed = failed = 0


def check(name, cond, detail=""):
    global passed, failed
    if cond:
        passed += 1
        print(f"ok {name}")
    else:
        failed += 1
        print(f"FAIL {name} {detail}")


def finish():
    print(f"{passed} passed, {failed} failed")
    sys.exit(1 if failed else 0)
