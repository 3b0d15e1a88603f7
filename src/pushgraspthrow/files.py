"""Reading the project's JSON files (scenarios, kernels, basket lists) with errors that name them."""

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
