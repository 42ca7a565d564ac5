layout(location = 0) in vec4 FrontColor;

void main()
{
	FragColor = FrontColor;
}
