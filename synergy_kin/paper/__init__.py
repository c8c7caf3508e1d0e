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

from typing import TYPE_CHECKING

from synergy_kin._lazy import lazy_attributes

if TYPE_CHECKING:
    from synergy_kin.paper.analysis import (
        analyse_hand_grasp,
    )
    from synergy_kin.paper.basis import (
        resolve_synergies,
    )
    from synergy_kin.paper.closed_grasps import (
        EPSILON_EDGES,
        ClosedGrasp,
        ClosedGrasps,
        closing_sign,
    )
    from synergy_kin.paper.closed_objects import (
        closing_object,
    )
    from synergy_kin.paper.columns import (
        COLUMN_METHODS,
        COLUMNS,
        ROWS,
        TABLE_NAMES,
        mapped_synergy_matrices,
    )
    from synergy_kin.paper.figure import (
        plot_rigid_body,
    )
    from synergy_kin.paper.parameters import (
        QualityParameters,
    )
    from synergy_kin.paper.placed_grasps import (
        PlacedGrasp,
        PlacedGrasps,
    )
    from synergy_kin.paper.placement import (
        Placement,
        place_points_on_object,
    )
    from synergy_kin.paper.quality import (
        GraspSource,
        QualityCell,
        QualityResults,
        QualityTable,
        TableGrasp,
    )
    from synergy_kin.paper.report import (
        write_quality_report,
    )
    from synergy_kin.paper.rigid_body import (
        RigidBodyResults,
        RigidBodyRun,
        rigid_body_experiment,
    )
    from synergy_kin.paper.setups import (
        HUMAN_CONTACTS,
        HUMAN_HAND,
        ROBOT_CONTACTS,
        TABLE_OBJECTS,
        GraspSetup,
        HandGrasp,
        grasp_setup,
    )
    from synergy_kin.paper.tables import (
        closed_quality_tables,
        quality_table,
        quality_tables,
    )

__getattr__, __dir__ = lazy_attributes(
    __name__,
    {
        "analyse_hand_grasp": "synergy_kin.paper.analysis",
        "resolve_synergies": "synergy_kin.paper.basis",
        "EPSILON_EDGES": "synergy_kin.paper.closed_grasps",
        "ClosedGrasp": "synergy_kin.paper.closed_grasps",
        "ClosedGrasps": "synergy_kin.paper.closed_grasps",
        "closing_sign": "synergy_kin.paper.closed_grasps",
        "closing_object": "synergy_kin.paper.closed_objects",
        "COLUMN_METHODS": "synergy_kin.paper.columns",
        "COLUMNS": "synergy_kin.paper.columns",
        "ROWS": "synergy_kin.paper.columns",
        "TABLE_NAMES": "synergy_kin.paper.columns",
        "mapped_synergy_matrices": "synergy_kin.paper.columns",
        "plot_rigid_body": "synergy_kin.paper.figure",
        "QualityParameters": "synergy_kin.paper.parameters",
        "PlacedGrasp": "synergy_kin.paper.placed_grasps",
        "PlacedGrasps": "synergy_kin.paper.placed_grasps",
        "Placement": "synergy_kin.paper.placement",
        "place_points_on_object": "synergy_kin.paper.placement",
        "GraspSource": "synergy_kin.paper.quality",
        "QualityCell": "synergy_kin.paper.quality",
        "QualityResults": "synergy_kin.paper.quality",
        "QualityTable": "synergy_kin.paper.quality",
        "TableGrasp": "synergy_kin.paper.quality",
        "write_quality_report": "synergy_kin.paper.report",
        "RigidBodyResults": "synergy_kin.paper.rigid_body",
        "RigidBodyRun": "synergy_kin.paper.rigid_body",
        "rigid_body_experiment": "synergy_kin.paper.rigid_body",
        "HUMAN_CONTACTS": "synergy_kin.paper.setups",
        "HUMAN_HAND": "synergy_kin.paper.setups",
        "ROBOT_CONTACTS": "synergy_kin.paper.setups",
        "TABLE_OBJECTS": "synergy_kin.paper.setups",
        "GraspSetup": "synergy_kin.paper.setups",
        "HandGrasp": "synergy_kin.paper.setups",
        "grasp_setup": "synergy_kin.paper.setups",
        "closed_quality_tables": "synergy_kin.paper.tables",
        "quality_table": "synergy_kin.paper.tables",
        "quality_tables": "synergy_kin.paper.tables",
    },
)

__all__ = [
    "HUMAN_HAND",
    "HUMAN_CONTACTS",
    "ROBOT_CONTACTS",
    "TABLE_OBJECTS",
    "COLUMNS",
    "COLUMN_METHODS",
    "ROWS",
    "TABLE_NAMES",
    "EPSILON_EDGES",
    "QualityParameters",
    "Placement",
    "HandGrasp",
    "GraspSetup",
    "QualityCell",
    "QualityTable",
    "QualityResults",
    "TableGrasp",
    "GraspSource",
    "PlacedGrasp",
    "PlacedGrasps",
    "ClosedGrasp",
    "ClosedGrasps",
    "RigidBodyRun",
    "RigidBodyResults",
    "resolve_synergies",
    "place_points_on_object",
    "grasp_setup",
    "analyse_hand_grasp",
    "mapped_synergy_matrices",
    "closing_sign",
    "closing_object",
    "quality_table",
    "quality_tables",
    "closed_quality_tables",
    "rigid_body_experiment",
    "plot_rigid_body",
    "write_quality_report",
]
