"""The project's JSON files: reading them with errors that name them, writing summaries and records."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

from pushgraspthrow.errors import PgtError


def read_json(path: str | Path, what: str, error: type[PgtError]) -> Any:
    """Parse the JSON file ``path``; a missing or malformed file raises ``error`` naming it."""
    try:
        return json.loads(Path(path).read_text())
    except FileNotFoundError:
        raise error(f"{path}: no such {what} file") from None
    except (json.JSONDecodeError, UnicodeDecodeError) as err:
        raise error(f"{path}: not valid JSON ({err})") from None


def write_json(path: str | Path, data: Any) -> None:
    """Write ``data`` as indented JSON, creating the folder."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps(data, indent=2) + "\n")


def write_jsonl(path: str | Path, records: list[dict[str, Any]]) -> None:
    """Write one JSON object per line (per-episode records), creating the folder."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    with open(path, "w") as f:
        f.writelines(json.dumps(r) + "\n" for r in records)


def read_jsonl(path: str | Path, what: str = "records", error: type[PgtError] = PgtError) -> list[dict[str, Any]]:
    """Read one JSON object per line; a missing or malformed file raises ``error`` naming it and the line."""
    try:
        lines = Path(path).read_text().splitlines()
    except FileNotFoundError:
        raise error(f"{path}: no such {what} file") from None
    records = []
    for n, line in enumerate(lines, 1):
        if line.strip():
            try:
                records.append(json.loads(line))
            except json.JSONDecodeError as err:
                raise error(f"{path}, line {n}: not valid JSON ({err})") from None
    return records
