void tutorial_main()
{
	gl_Position = ftransform_gl();
}
