# The package's names, one line each: type checkers read them here, and at run time
# lazy_loader.attach_stub (__init__.py) imports a name's module when the name is first used.
from .camera import Camera as Camera
from .camera import ReplayCapture as ReplayCapture
from .images import TimedImage as TimedImage
from .tracked import TrackedRecording as TrackedRecording
from .tracked import collect as collect
from .video import VideoFile as VideoFile
