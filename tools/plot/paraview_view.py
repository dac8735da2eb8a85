"""What the pvbatch picture scripts share: a white render view without the orientation axes."""


def white(view):
    view.OrientationAxesVisibility = 0
    view.Background = [1, 1, 1]
    try:
        view.UseColorPaletteForBackground = 0  # ParaView 5.10+: the palette would override the background
    except AttributeError:
        pass
