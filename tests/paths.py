"""Where the tests find the project's files: the checkout's folders and the packaged example scenes."""

from pathlib import Path

TESTS = Path(__file__).resolve().parent
ROOT = TESTS.parent
DOCS = ROOT / "docs"
DATA = TESTS / "data"
SUPPORT_PLUGINS = TESTS / "support_plugins"
#: The example scenes that ship inside the package (``bendoframe run example:reference``).
EXAMPLES = ROOT / "bendoframe" / "examples"
#: The worked third-party support with parameters (springs at the far end).
SPRING_SUPPORT = DOCS / "examples" / "spring_support"
#: The plugin guide's own worked package: a free/clamped and a pinned/pinned support, an observer.
GUIDE_PLUGINS = DOCS / "examples" / "guide_plugins"
