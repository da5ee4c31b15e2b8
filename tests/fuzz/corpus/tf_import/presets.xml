X<?xml version="1.0"?>
<MRML><VolumeProperty name="CT-Test" shade="1" gradientOpacity="4 0 1 255 1" scalarOpacity="4 0 0 100 1" colorTransfer="8 0 1 0 0 100 0 0 1"/></MRML>
