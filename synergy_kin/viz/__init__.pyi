# The package's names, one line each: type checkers read them here, and at run time
# lazy_loader.attach_stub (__init__.py) imports a name's module when the name is first used.
from .grasp_scene import GraspSceneInfo as GraspSceneInfo
from .grasp_scene import build_grasp_scene as build_grasp_scene
from .grasp_scene import export_grasp_html as export_grasp_html
from .html_export import export_html as export_html
from .live import LiveView as LiveView
from .live import show as show
from .live_retarget import LiveRetargetView as LiveRetargetView
from .retarget_info import RetargetSceneInfo as RetargetSceneInfo
from .retarget_scene import MAX_FRAMES as MAX_FRAMES
from .retarget_scene import build_retarget_scene as build_retarget_scene
from .retarget_scene import export_retarget_html as export_retarget_html
from .scene import SceneInfo as SceneInfo
from .scene import build_scene as build_scene
from .scene_parts import frame_indices as frame_indices
from .style import HUMAN_COLOR as HUMAN_COLOR
from .style import ROBOT_COLOR as ROBOT_COLOR
from .style import SCENE_ROOT as SCENE_ROOT
