layout(location = 0) out vec4 FrontColor;

void tutorial_main()
{
	FrontColor = clamp_vertex_color(Color);
	gl_Position = ftransform_gl();
}
