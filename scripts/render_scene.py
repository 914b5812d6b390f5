"""pvbatch script of scripts/render: the last snapshot of OUTPUT_DIR with the deck, as render.png."""
import os
import sys

from paraview.simple import (ColorBy, GetActiveCamera, GetActiveViewOrCreate,
                             GetColorTransferFunction, Glyph, OpenDataFile, ResetCamera,
                             SaveScreenshot, Show)

out = sys.argv[1]
view = GetActiveViewOrCreate("RenderView")
view.ViewSize = [1400, 700]
view.Background = [1.0, 1.0, 1.0]
try:
    view.UseColorPaletteForBackground = 0
except AttributeError:
    pass

particles = OpenDataFile(os.path.join(out, "particles.xdmf"))
times = list(particles.TimestepValues or [0.0])
view.ViewTime = times[-1]
spheres = Glyph(Input=particles, GlyphType="Sphere")
spheres.ScaleArray = ["POINTS", "radius"]
spheres.ScaleFactor = 2.0  # the unit glyph has radius 0.5
spheres.GlyphMode = "All Points"
spheres.GlyphType.ThetaResolution = 16
spheres.GlyphType.PhiResolution = 12
shown = Show(spheres, view)
ColorBy(shown, ("POINTS", "size_class"))
GetColorTransferFunction("size_class").ApplyPreset("Jet", True)
shown.SetScalarBarVisibility(view, True)

screen_file = os.path.join(out, "screen.xdmf")
if os.path.exists(screen_file):
    deck = Show(OpenDataFile(screen_file), view)
    deck.DiffuseColor = [0.45, 0.45, 0.5]
    deck.AmbientColor = [0.45, 0.45, 0.5]

view.CameraPosition = [0.3, -0.9, 0.6]
view.CameraFocalPoint = [0.3, 0.05, 0.0]
view.CameraViewUp = [0.0, 0.0, 1.0]
ResetCamera()
GetActiveCamera().Dolly(1.8)
png = os.path.join(out, "render.png")
SaveScreenshot(png, view, ImageResolution=[1400, 700])
print(png)
