# Type stubs of turnlab.study (python/turnlab/study.py, docs/cluster.md).
import os
from typing import Any

def run(study: str | os.PathLike[str], client: Any = None, out: str | os.PathLike[str] | None = None,
        shard: str | None = None, keep_logs: bool = False, figures: bool = True,
        track: bool = False, progress: bool = True) -> str: ...
def main(argv: list[str] | None = None) -> int: ...
