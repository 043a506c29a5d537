"""``python -m ldw_demo``: the same as the ``ldw-demo`` command."""

from ldw_demo.cli import main

raise SystemExit(main())
