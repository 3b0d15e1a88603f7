"""Write the ten Task 1 test scenarios (pushgraspthrow.eval.suites.task1_scenarios) as the
package's scenario files, so that users can inspect, edit and pass them with --scenarios.

    python tools/make_task1_scenarios.py
"""

from pushgraspthrow.eval.suites import shipped_task1_dir, task1_scenarios


def main() -> None:
    folder = shipped_task1_dir()
    folder.mkdir(parents=True, exist_ok=True)
    for scenario in task1_scenarios():
        scenario.save(folder / f"{scenario.name}.json")
        print(folder / f"{scenario.name}.json")


if __name__ == "__main__":
    main()
