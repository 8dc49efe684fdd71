camera: 42
