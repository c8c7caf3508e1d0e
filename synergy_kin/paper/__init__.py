"""The reproduction of the seed paper's section IV (Gioioso et al.): Tables I-II and Fig. 4.

Section IV compares, on a sphere and a cube, the grasp the paradigmatic hand makes with its own
synergies (column P) against the grasps two robot hands make with the synergies mapped onto them:
the virtual ellipsoid (VE, the paper's method), the virtual sphere (VS, the T-RO 2013 / SynGrasp
variant), joint-to-joint (JtJ) and fingertip (F) mappings. Each cell is the minimum of SynGrasp's
force-closure cost (:func:`synergy_kin.grasp.analyse_grasp`) over the internal forces the synergy
subset can control, or "-" when force closure is not achievable. The grasps rated come from a
grasp source: the contacts placed on the objects (the paper's tables) or the hands closed along
synergy 1; one table builder and one report serve every source. Fig. 4 drives the paradigmatic
hand along a rigid-body motion of its grasp (a constant synergy rate in the null space of the
contact-force map) and compares the object-centre paths the mappings produce on the robots.
Units are SI throughout (m, rad, N).

Modules, in the order of the flow:

- :mod:`~synergy_kin.paper.parameters`: :class:`QualityParameters` (SynGrasp's grasp parameters);
- :mod:`~synergy_kin.paper.basis`: :func:`resolve_synergies`, the synergy-basis argument;
- :mod:`~synergy_kin.paper.placement`: :func:`place_points_on_object`, contacts onto the surface;
- :mod:`~synergy_kin.paper.setups`: :func:`grasp_setup`, the set-ups and how they are built;
- :mod:`~synergy_kin.paper.analysis`: :func:`analyse_hand_grasp`, one hand's grasp analysis;
- :mod:`~synergy_kin.paper.columns`: the tables' rows and columns, :func:`mapped_synergy_matrices`;
- :mod:`~synergy_kin.paper.quality`: :class:`QualityTable` and the :class:`GraspSource` it is
  built from;
- :mod:`~synergy_kin.paper.placed_grasps`: :class:`PlacedGrasps`, the set-ups' hand-placed grasps;
- :mod:`~synergy_kin.paper.closed_objects`: :func:`closing_object`, the objects hands close on;
- :mod:`~synergy_kin.paper.closed_grasps`: :class:`ClosedGrasps`, grasps made by closing the
  hands along synergy 1;
- :mod:`~synergy_kin.paper.tables`: :func:`quality_tables`, Tables I-II from any grasp source;
- :mod:`~synergy_kin.paper.rigid_body`: :func:`rigid_body_experiment`, Fig. 4;
- :mod:`~synergy_kin.paper.figure`: :func:`plot_rigid_body`, Fig. 4 drawn;
- :mod:`~synergy_kin.paper.report`: :func:`write_quality_report`, Markdown, CSV and JSON.
"""

import lazy_loader

__getattr__, __dir__, __all__ = lazy_loader.attach_stub(__name__, __file__)
