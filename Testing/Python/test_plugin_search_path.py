"""With PV_PLUGIN_PATH set to the plugin's folder, pvpython loads AngioFusion by itself, and
LoadDistributedPlugin finds it by name as Tools > Manage Plugins does."""
import os
import sys

from paraview import servermanager
from paraview.simple import *

print("PV_PLUGIN_PATH =", os.environ.get("PV_PLUGIN_PATH", ""))
passed = failed = 0
autoloaded = servermanager.ProxyManager().GetPrototypeProxy("sources", "StereotacticPhantom") is not None
print("loaded at start-up:", autoloaded)
passed, failed = (passed + 1, failed) if autoloaded else (passed, failed + 1)
LoadDistributedPlugin("AngioFusion", remote=False, ns=globals())
by_name = "StereotacticPhantom" in globals()
print("loaded by name:", by_name)
passed, failed = (passed + 1, failed) if by_name else (passed, failed + 1)
print("%d passed, %d failed" % (passed, failed))
sys.exit(1 if failed else 0)
