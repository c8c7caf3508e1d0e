# The package's names, one line each: type checkers read them here, and at run time
# lazy_loader.attach_stub (__init__.py) imports a name's module when the name is first used.
from .basis import SynergyBasis as SynergyBasis
from .default import DEFAULT_SYNERGIES_PATH as DEFAULT_SYNERGIES_PATH
from .default import default_synergies as default_synergies
from .formats import npz_bytes as npz_bytes
from .learn import learn_synergies as learn_synergies
from .learn import read_postures as read_postures
