# The package's names, one line each: type checkers read them here, and at run time
# lazy_loader.attach_stub (__init__.py) imports a name's module when the name is first used.
from .ellipsoid import DEGENERATE_RADIUS as DEGENERATE_RADIUS
from .ellipsoid import MAX_ITERATIONS as MAX_ITERATIONS
from .ellipsoid import RANK_TOL as RANK_TOL
from .ellipsoid import THICKNESS_FRACTION as THICKNESS_FRACTION
from .ellipsoid import EllipsoidFit as EllipsoidFit
from .ellipsoid import affine_hull as affine_hull
from .ellipsoid import ellipsoid_contains as ellipsoid_contains
from .ellipsoid import mvee as mvee
from .matrix import MIN_AXIS_RATIO as MIN_AXIS_RATIO
from .matrix import ellipsoid_matrix as ellipsoid_matrix
from .matrix import object_matrix as object_matrix
from .matrix import object_pinv as object_pinv
from .matrix import object_rates as object_rates
from .matrix import scale_matrix as scale_matrix
from .matrix import sphere_matrix as sphere_matrix
from .sphere import min_enclosing_sphere as min_enclosing_sphere
from .sphere import min_enclosing_sphere_warm as min_enclosing_sphere_warm
from .virtual_object import VIRTUAL_OBJECT_KINDS as VIRTUAL_OBJECT_KINDS
from .virtual_object import VirtualObject as VirtualObject
from .virtual_object import VirtualShape as VirtualShape
from .virtual_object import fit_ellipsoid as fit_ellipsoid
from .virtual_object import fit_shape as fit_shape
from .virtual_object import fit_sphere as fit_sphere
from .virtual_object import fit_virtual_object as fit_virtual_object
