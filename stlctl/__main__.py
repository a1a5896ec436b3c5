"""``python -m stlctl``: the same as the ``stlctl`` command."""

from stlctl.entry import main

main()
